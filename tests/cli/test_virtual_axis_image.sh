#!/usr/bin/env bash
# aquasim virtual-axis --image: the firmware on the QEMU image, the plant
# on the host, the bench master's frames relayed. The image answers hello
# and status over the pty, takes a parameter set, and on the shell's tick
# frames enables and moves the simulated piston 0.25 -> 0.26 m to within
# 0.5 mm (the default design settles a 10 mm step in ~0.15 s of axis
# time; the master's 6 s wait gives it several hundred ticks even at the
# ~80 ticks/s QEMU manages on a loaded 2-core machine). SIGINT: exit 0,
# symlink removed. Bounded polls only.
set -u
sim="$1"; image="$2"
tmp=$(mktemp -d); fails=0
fail() { echo "FAILED: $*" >&2; fails=$((fails + 1)); }
"$sim" virtual-axis --image "$image" --flash "$tmp/f.bin" >/dev/null 2>&1; [ $? -eq 2 ] || fail "--image with --flash not refused"
"$sim" virtual-axis --image "$image" --speed max --link "$tmp/q.pty" >"$tmp/out" 2>"$tmp/err" & pid=$!
trap 'kill -9 $pid 2>/dev/null; rm -rf "$tmp"' EXIT
for _ in $(seq 1000); do [ -e "$tmp/q.pty" ] && break; sleep 0.02; done
[ -e "$tmp/q.pty" ] || fail "no pty symlink within 20 s"
"$sim" params >"$tmp/axis.txt"
out=$("$sim" board params-apply status --params "$tmp/axis.txt" --serial "$tmp/q.pty" 2>&1) || fail "apply: $out"
grep -q '^state DISABLED' <<<"$out" || fail "the image did not leave INIT on its tick frames: $out"
out=$("$sim" board --link-timeout-ms 2000 enable wait 0.5 move 0.26 wait 6 status disable --serial "$tmp/q.pty" 2>&1) \
  || fail "move: $out"
pos=$(grep '^state ACTIVE' <<<"$out" | tail -1 | sed 's/.*position \([0-9.]*\) m.*/\1/')
awk -v p="$pos" 'BEGIN { exit !(p > 0.2595 && p < 0.2605) }' || fail "move to 0.26 m ended at '$pos' m: $out"
echo "QEMU image as a virtual axis: move 0.25 -> 0.26 m, position $pos m"
kill -INT $pid; wait $pid; rc=$?
[ $rc -eq 0 ] || fail "exit $rc after SIGINT"
[ -e "$tmp/q.pty" ] && fail "symlink left after SIGINT"
echo "test_virtual_axis_image: $fails failed"
[ "$fails" -eq 0 ]
