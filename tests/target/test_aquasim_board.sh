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
[ $fail -eq 0 ] && echo "test_aquasim_board: all checks passed"
exit $fail
