#!/usr/bin/env bash
# aquasim run's summary (issue 17): a move cut short by --duration is
# flagged on the summary line, in a warning line and in the JSON; a move
# that settled is not; the printed final error is the CSV's last row.
set -u
sim=$(realpath "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
fail() { echo "FAILED: $*" >&2; fails=$((fails + 1)); }

# final_error_of <csv> <target>: target - x1 of the last row, as the summary prints it (%.3e).
# The target is the float the firmware is given, widened: 0.3f, 0.28f.
t03=0.30000001192092896
t028=0.2800000011920929
final_error_of() { tail -1 "$1" | awk -F, -v r="$2" '{ printf "%.3e", r - $4 }'; }

# The default S-curve 0.25 -> 0.3 m needs 0.553 s: 0.4 s cuts it short.
"$sim" run --start 0.25 --target 0.3 --duration 0.4 --csv "$work/short.csv" --json "$work/short.json" \
  >"$work/short.txt" 2>&1 || fail "cut-short move exited $?"
grep -q "settling(2%)=not settled" "$work/short.txt" || fail "cut-short move not flagged: $(cat "$work/short.txt")"
grep -q "^warning: the run ended at 0.4000 s before the move to 0.3 m settled" "$work/short.txt" \
  || fail "cut-short move: no warning line: $(cat "$work/short.txt")"
grep -q "final_error=$(final_error_of "$work/short.csv" $t03) m" "$work/short.txt" \
  || fail "cut-short final error is not the last row's: $(final_error_of "$work/short.csv" $t03) vs $(cat "$work/short.txt")"
grep -q '"settled": false' "$work/short.json" || fail "cut-short JSON not 'settled: false'"
grep -q '"warnings": \["the run ended at 0.4000 s' "$work/short.json" || fail "cut-short JSON has no warning"

# 1 s: settled, no warning.
"$sim" run --start 0.25 --target 0.3 --duration 1 --csv "$work/long.csv" --json "$work/long.json" \
  >"$work/long.txt" 2>&1 || fail "settled move exited $?"
grep -Eq "settling\(2%\)=0\.55[0-9]{2} s band=1\.0e-03 m" "$work/long.txt" || fail "settled move: $(cat "$work/long.txt")"
grep -q "^warning:" "$work/long.txt" && fail "settled move printed a warning: $(cat "$work/long.txt")"
grep -q "final_error=$(final_error_of "$work/long.csv" $t03) m" "$work/long.txt" || fail "settled final error not the last row's"
grep -q '"settled": true' "$work/long.json" && grep -q '"warnings": \[\]' "$work/long.json" \
  || fail "settled JSON: $(cat "$work/long.json")"

# A fault run: r keeps the setpoint, the final error is the piston's distance from the target.
"$sim" run --scenario short --fault valve-stuck@0.02 --csv "$work/fault.csv" >"$work/fault.txt" 2>&1 \
  || fail "fault run exited $?"
[ "$(tail -1 "$work/fault.csv" | cut -d, -f2)" = "0.28" ] || fail "fault run: r of the last row is not 0.28"
grep -q "final_error=$(final_error_of "$work/fault.csv" $t028) m" "$work/fault.txt" || fail "fault final error: $(cat "$work/fault.txt")"
grep -q "^fault valve-stuck injected at 0.0200 s: detected at" "$work/fault.txt" || fail "fault line: $(cat "$work/fault.txt")"

if command -v python3 >/dev/null; then
  for j in short long; do python3 -m json.tool "$work/$j.json" >/dev/null || fail "$j.json is not JSON"; done
fi
[ "$fails" -eq 0 ] && echo "test_run_summary: all checks passed"
exit $((fails > 0))
