#!/usr/bin/env bash
# aquasim board against the QEMU image: status and fault history answer,
# a drive request is refused there (no ticks of its own) with exit 1 and
# one line, a bad action or a missing target is a usage error (exit 2);
# a parameter file is applied, stored and read back, a design the board
# refuses names the board's reason, a bad file is refused before the link.
# usage: test_aquasim_board.sh AQUASIM IMAGE
set -u
aquasim=$1 image=$2
fail=0
out=$("$aquasim" board status faults --pil "$image" 2>&1); rc=$?
echo "$out"
[ $rc -eq 0 ] || { echo "FAILED: status faults exit $rc"; fail=1; }
grep -q '^status: state INIT, 0.000 s since boot, .* (status word 0x0008)$' <<<"$out" || { echo "FAILED: no INIT status line"; fail=1; }
grep -q '^faults: 0 held (newest first)$' <<<"$out" || { echo "FAILED: no history line"; fail=1; }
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
# The valve test (docs/technician.md): refused by the QEMU image, which is
# in INIT without ticks of its own, with the board's reason, exit 1; a
# voltage beyond 2 V is a usage error before the link.
out=$("$aquasim" board valve-test --pil "$image" 2>&1); rc=$?
echo "$out"
[ $rc -eq 1 ] || { echo "FAILED: valve-test on QEMU exit $rc (expected 1)"; fail=1; }
grep -q '^aquasim board valve-test: target refused the valve test: not allowed in the device.s present state (detail 8)$' <<<"$out" ||
  { echo "FAILED: no valve-test refusal line"; fail=1; }
"$aquasim" board valve-test --test-volts 2.5 --pil "$image" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || { echo "FAILED: --test-volts 2.5 exit $rc (expected 2)"; fail=1; }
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
# Parameters (docs/commissioning.md, Store and Verify): in one session
# (the emulated flash lives as long as QEMU) show the boot set, apply a
# file with Kp 4000, show it (still source defaults, sequence 0), store it,
# show it (flash slot 0, sequence 1); the last block is the file itself.
"$aquasim" params --kp 4000 --out "$tmp/axis.txt"
out=$("$aquasim" board params-show params-apply params-show params-store params-show --params "$tmp/axis.txt" \
      --pil "$image" 2>&1); rc=$?
grep -e '^aquasim' -e 'fields sent' -e '^# the board' -e '^design.kp_v_per_m' <<<"$out"
n=$(grep -c '^[^#]' "$tmp/axis.txt")  # the file's key lines
[ $rc -eq 0 ] || { echo "FAILED: params-show/apply/store exit $rc"; fail=1; }
block() { awk -v n="$1" '/^# the board.s active set/{b++} b==n && !/^[0-9]+ fields sent/' <<<"$out"; }
grep -q '^# the board.s active set: source defaults, sequence 0$' <<<"$(block 1)" || { echo "FAILED: boot set not defaults/0"; fail=1; }
grep -q '^design.kp_v_per_m = auto$' <<<"$(block 1)" || { echo "FAILED: boot Kp not auto (the plant-relative default, 2500 V/m for the paper's plant)"; fail=1; }
grep -q "^$n fields sent, applied (loop configured); active set: defaults, sequence 0$" <<<"$out" || { echo "FAILED: no applied line"; fail=1; }
grep -q '^design.kp_v_per_m = 4000$' <<<"$(block 2)" || { echo "FAILED: applied Kp not 4000"; fail=1; }
grep -q '^# the board.s active set: source defaults, sequence 0$' <<<"$(block 2)" || { echo "FAILED: apply changed the source"; fail=1; }
# The store says what it does before the wait (QEMU: emulated flash), then
# the result with the time it took.
grep -q "^storing: design check, erase one flash sector, program [0-9]* words (emulated flash: no erase time)$" <<<"$out" ||
  { echo "FAILED: no storing line"; fail=1; }
grep -A1 '^storing: ' <<<"$out" | grep -q "^$n fields sent, stored in [0-9]*\.[0-9][0-9][0-9] s; active set: flash slot 0, sequence 1$" ||
  { echo "FAILED: no stored line (with its time) after the storing line"; fail=1; }
grep -q '^# the board.s active set: source flash slot 0, sequence 1$' <<<"$(block 3)" || { echo "FAILED: stored set not slot 0/1"; fail=1; }
diff <(block 3 | tail -n +2) "$tmp/axis.txt" || { echo "FAILED: the stored set differs from the file"; fail=1; }
# A design the board's design check refuses (the filtered differentiator
# at p_f = 100 rad/s, as tests/target/test_params_qemu.cc): exit 1, the
# storing line, then the board's reason in one line, nothing after it
# (the show never runs).
printf 'design.estimator = differentiator\ndesign.differentiator_bandwidth_rad_s = 100\n' >"$tmp/unstable.txt"
out=$("$aquasim" board params-store params-show --params "$tmp/unstable.txt" --pil "$image" 2>&1); rc=$?
echo "$out"
[ $rc -eq 1 ] || { echo "FAILED: refused design exit $rc (expected 1)"; fail=1; }
[ "$(tail -n +2 <<<"$out")" = "aquasim board params-store: design refused by the board: the closed loop with the filtered differentiator is not stable at 1 kHz (|z| >= 1)" ] ||
  { echo "FAILED: not the board's one-line reason after the storing line"; fail=1; }
[ "$(wc -l <<<"$out")" -eq 2 ] && grep -q '^storing: ' <<<"$(head -1 <<<"$out")" || { echo "FAILED: not storing + reason"; fail=1; }
# Bad files and flags: one line, exit 2, nothing sent (the status action
# before them would have printed the board's state).
printf 'design.kp_v_per_m = 40000\n' >"$tmp/range.txt"
printf 'limits.soft_max_m = 0.7\n' >"$tmp/limits.txt"
for bad in "status params-store --params $tmp/range.txt" "status params-apply --params $tmp/limits.txt" \
           "status params-store --params $tmp/missing.txt" "status params-store" "status --params $tmp/axis.txt"; do
  out=$("$aquasim" board $bad --pil "$image" 2>&1); rc=$?
  [ $rc -eq 2 ] || { echo "FAILED: '$bad' exit $rc (expected 2)"; fail=1; }
  [ "$(wc -l <<<"$out")" -eq 1 ] || { echo "FAILED: '$bad' printed more than one line: $out"; fail=1; }
  ! grep -q '^status: ' <<<"$out" || { echo "FAILED: '$bad' reached the board"; fail=1; }
  echo "$bad: $out"
done
rm -rf "$tmp"
[ $fail -eq 0 ] && echo "test_aquasim_board: all checks passed"
exit $fail
