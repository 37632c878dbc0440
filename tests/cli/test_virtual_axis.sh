#!/usr/bin/env bash
# aquasim virtual-axis as a master meets it: the firmware application
# served on a pty, driven by `aquasim board ... --serial` unchanged.
#  - bench syntax: a value after move/wait, out-of-range values and a
#    stray number are usage errors (exit 2) before anything is sent;
#  - --speed max: hello/status/params answer; a stored set survives a
#    stop (SIGTERM: exit 0, symlink removed, "valve disabled") and a
#    restart (source flash slot 0, sequence 1, the stored Kp);
#  - --speed 10: params-apply, enable, a move 0.25 -> 0.31 m ends within
#    0.2 mm (the type-1 loop settles in ~0.1 s; 3 s of axis time given);
#  - a plant fault through the control file (valve-sign) is caught by the
#    valve-direction monitor (fault code 14) after the move, and reset;
#  - kill -9 in the middle of a store (the flash's erase and word times
#    modelled) leaves the previous set valid; after the commit word, the
#    new one (as the power-cut test does for the flash logic word by word).
# No fixed sleeps: every wait is a bounded poll for a condition.
set -u
sim="$1"
tmp=$(mktemp -d); fails=0
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAILED: $*" >&2; fails=$((fails + 1)); }
# until_true CMD...: polls CMD every 20 ms, at most 10 s.
until_true() { for _ in $(seq 500); do "$@" && return 0; sleep 0.02; done; return 1; }
# start NAME ARGS...: a virtual axis serving $tmp/NAME.pty; sets $pid.
start() {
  local name="$1"; shift
  "$sim" virtual-axis --link "$tmp/$name.pty" "$@" >"$tmp/$name.out" 2>"$tmp/$name.err" &
  pid=$!; pids+=("$pid")
  until_true test -e "$tmp/$name.pty" || fail "$name: no pty symlink within 10 s"
}
# stop: SIGTERM, exit 0, the symlink gone, the valve off.
stop() {
  local name="$1"
  kill -TERM "$pid"; wait "$pid"; local rc=$?
  [ $rc -eq 0 ] || fail "$name: exit $rc after SIGTERM"
  [ -e "$tmp/$name.pty" ] && fail "$name: symlink left after SIGTERM"
  grep -q 'stopped at tick [0-9]*: valve disabled' "$tmp/$name.out" || fail "$name: no clean stop line"
}
word() { od -A n -t x4 -j $(( (256 * $2 + $3) * 4 )) -N 4 "$1" | tr -d ' '; }

"$sim" params >"$tmp/axis.txt"
sed 's/^design.kp_v_per_m = auto/design.kp_v_per_m = 2000/' "$tmp/axis.txt" >"$tmp/kp2000.txt"
sed 's/^design.kp_v_per_m = auto/design.kp_v_per_m = 2100/' "$tmp/axis.txt" >"$tmp/kp2100.txt"

# Usage errors of the shell itself (exit 2, nothing started).
"$sim" virtual-axis --speed 0 >/dev/null 2>&1; [ $? -eq 2 ] || fail "--speed 0 not refused"
head -c 100 /dev/zero >"$tmp/short.bin"
err=$("$sim" virtual-axis --flash "$tmp/short.bin" 2>&1 >/dev/null); [ $? -eq 2 ] || fail "short flash image not refused"
grep -q 'not a flash image' <<<"$err" || fail "short flash image: '$err'"
touch "$tmp/regular"
"$sim" virtual-axis --link "$tmp/regular" >/dev/null 2>&1; [ $? -eq 2 ] || fail "--link onto a regular file not refused"

start a --speed max --flash "$tmp/flash.bin"
pty="$tmp/a.pty"
for bad in "move 0.9" "enable 0.3" "wait -1" "wait 4000"; do
  "$sim" board $bad --serial "$pty" >/dev/null 2>&1; [ $? -eq 2 ] || fail "board $bad not a usage error"
done
out=$("$sim" board status faults params-show --serial "$pty" 2>&1) || fail "status at max speed: $out"
grep -q '^status: state INIT' <<<"$out" || fail "a fresh axis is not in INIT: $out"
grep -q '^# the board.s active set: source defaults, sequence 0$' <<<"$out" || fail "fresh flash not defaults"
out=$("$sim" board params-store --params "$tmp/kp2000.txt" --serial "$pty" 2>&1) || fail "store: $out"
grep -q 'active set: flash slot 0, sequence 1' <<<"$out" || fail "store: $out"
stop a
[ "$(stat -c %s "$tmp/flash.bin")" -eq 2048 ] || fail "flash file not 2048 bytes"

start b --speed 10 --flash "$tmp/flash.bin" --control "$tmp/ctl"
pty="$tmp/b.pty"
grep -q 'parameter set: from the flash' "$tmp/b.out" || fail "restart: not booted from the flash"
out=$("$sim" board params-show --serial "$pty" 2>&1)
grep -q '^# the board.s active set: source flash slot 0, sequence 1$' <<<"$out" || fail "restart: stored set not active"
grep -qx 'design.kp_v_per_m = 2000' <<<"$out" || fail "restart: stored Kp not 2000"
"$sim" board params-apply --params "$tmp/kp2000.txt" --serial "$pty" >/dev/null || fail "params-apply refused"
out=$("$sim" board --link-timeout-ms 2000 enable wait 0.3 move 0.31 wait 0.3 status disable --serial "$pty" 2>&1) \
  || fail "move: $out"
pos=$(grep '^after wait: state ACTIVE' <<<"$out" | tail -1 | sed 's/.*position \([0-9.]*\) m.*/\1/')
awk -v p="$pos" 'BEGIN { exit !(p > 0.3098 && p < 0.3102) }' || fail "move to 0.31 m ended at '$pos' m"
echo "move 0.25 -> 0.31 m at --speed 10: position $pos m"
echo valve-sign >>"$tmp/ctl"
until_true grep -q 'valve-sign injected at tick' "$tmp/b.err" || fail "control file line not taken"
out=$("$sim" board enable wait 0.2 move 0.28 wait 0.3 faults --serial "$pty" 2>&1) || fail "fault run: $out"
grep -qE '(valve-direction|innovation) at .* reaction FAULT_DISABLED' <<<"$out" || fail "reversed valve not caught: $out"
out=$("$sim" board disable reset wait 0.1 status --serial "$pty" 2>&1) || fail "reset: $out"
grep -q '^status: state DISABLED' <<<"$out" || fail "reset did not reach DISABLED: $out"
stop b

# kill -9 inside a store (erase and word times modelled: 75 words, commit
# last). cut NAME WHEN FLAGS... -- SLOT SEQ KP: store Kp 2100, kill -9 the
# axis once WHEN holds, restart: the active set must be SLOT/SEQ with KP.
mid() { [ "$(word "$tmp/flash.bin" 1 10)" != ffffffff ] && [ "$(word "$tmp/flash.bin" 1 0)" = ffffffff ]; }
committed() { [ "$(word "$tmp/flash.bin" 1 0)" != ffffffff ]; }
cut() {
  local name="$1" when="$2"; shift 2
  local flags=(); while [ "$1" != -- ]; do flags+=("$1"); shift; done; shift
  start "$name" --speed max --flash "$tmp/flash.bin" "${flags[@]}"
  "$sim" board params-store --params "$tmp/kp2100.txt" --serial "$tmp/$name.pty" >/dev/null 2>&1 & local store=$!
  until_true "$when" || fail "$name: the store never reached '$when'"
  kill -9 "$pid"; wait "$pid" 2>/dev/null; wait "$store" 2>/dev/null
  start "$name-after" --speed max --flash "$tmp/flash.bin"
  out=$("$sim" board params-show --serial "$tmp/$name-after.pty" 2>&1)
  grep -q "source flash slot $1, sequence $2\$" <<<"$out" || fail "$name: not slot $1 / sequence $2: $(head -1 <<<"$out")"
  grep -qx "design.kp_v_per_m = $3" <<<"$out" || fail "$name: Kp not $3"
  stop "$name-after"
}
cut before-commit mid --flash-erase-ms 100 --flash-word-us 20000 -- 0 1 2000
cut after-commit committed --flash-word-us 20000 -- 1 2 2100

echo "test_virtual_axis: $fails failed"
[ "$fails" -eq 0 ]
