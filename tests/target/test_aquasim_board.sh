#!/usr/bin/env bash
# aquasim board against the QEMU image: status and fault history answer,
# a drive request is refused there (no ticks of its own) with exit 1 and
# one line, a bad action or a missing target is a usage error (exit 2).
# usage: test_aquasim_board.sh AQUASIM IMAGE
set -u
aquasim=$1 image=$2
fail=0
out=$("$aquasim" board status faults --pil "$image" 2>&1); rc=$?
echo "$out"
[ $rc -eq 0 ] || { echo "FAILED: status faults exit $rc"; fail=1; }
grep -q '^state INIT, status word 0x0008, tick 0' <<<"$out" || { echo "FAILED: no INIT status line"; fail=1; }
grep -q '^fault history: 0 held, 0 since the last clear' <<<"$out" || { echo "FAILED: no history line"; fail=1; }
out=$("$aquasim" board enable --pil "$image" 2>&1); rc=$?
echo "$out"
[ $rc -eq 1 ] || { echo "FAILED: enable on QEMU exit $rc (expected 1)"; fail=1; }
grep -q 'not allowed in the device.s present state' <<<"$out" || { echo "FAILED: no refusal line"; fail=1; }
"$aquasim" board frobnicate --pil "$image" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || { echo "FAILED: bad action exit $rc (expected 2)"; fail=1; }
"$aquasim" board status >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || { echo "FAILED: no target exit $rc (expected 2)"; fail=1; }
"$aquasim" board move --setpoint 0.7 --pil "$image" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || { echo "FAILED: setpoint outside the stroke exit $rc (expected 2)"; fail=1; }
# Telemetry: arm, trigger, timing answer on the QEMU image; a download of
# a capture that never freezes (no ticks) ends with one line, exit 1, and
# no CSV; bad telemetry flags are usage errors with no file either.
tmp=$(mktemp -d)
out=$("$aquasim" board trace-arm --post-ticks 10 timing --json "$tmp/t.json" trace-trigger --pil "$image" 2>&1); rc=$?
echo "$out"
[ $rc -eq 0 ] || { echo "FAILED: trace-arm timing trace-trigger exit $rc"; fail=1; }
grep -q '^trace armed: 10 ticks after the trigger' <<<"$out" || { echo "FAILED: no armed line"; fail=1; }
grep -q '"timestamp_hz": 25000000' "$tmp/t.json" || { echo "FAILED: no timing JSON"; fail=1; }
out=$("$aquasim" board trace-arm trace-download --freeze-wait 0.1 --csv "$tmp/x.csv" --pil "$image" 2>&1); rc=$?
echo "$out"
[ $rc -eq 1 ] || { echo "FAILED: unfrozen download exit $rc (expected 1)"; fail=1; }
grep -q 'did not freeze within 100 ms' <<<"$out" || { echo "FAILED: no freeze line"; fail=1; }
[ ! -e "$tmp/x.csv" ] || { echo "FAILED: a CSV was written"; fail=1; }
for bad in "trace-arm --post-ticks 512" "trace-arm --trigger sometimes" "trace-download" "status --csv $tmp/y.csv" \
           "status --json $tmp/y.json" "trace-download --csv $tmp/y.csv --freeze-wait -1"; do
  out=$("$aquasim" board $bad --pil "$image" 2>&1); rc=$?
  [ $rc -eq 2 ] || { echo "FAILED: '$bad' exit $rc (expected 2)"; fail=1; }
  [ "$(wc -l <<<"$out")" -eq 1 ] || { echo "FAILED: '$bad' printed more than one line: $out"; fail=1; }
  [ ! -e "$tmp/y.csv" ] && [ ! -e "$tmp/y.json" ] || { echo "FAILED: '$bad' wrote a file"; fail=1; }
done
rm -rf "$tmp"
[ $fail -eq 0 ] && echo "test_aquasim_board: all checks passed"
exit $fail
