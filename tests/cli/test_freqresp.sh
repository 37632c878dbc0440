#!/usr/bin/env bash
# aquasim freqresp (issue 19, docs/technician.md "Frequency response"):
# on the linear plant with 5 um sensor noise (seeded), the measured closed
# loop y/r and plant y/u are within 0.5 dB and 5 deg of the design's model
# at every one of >= 20 frequencies from 1 to 50 Hz, in <= 30 s of axis
# time. The model is not the measurement: on a plant whose Kqa is 1.25x
# the design's, the measured plant gain sits 20 log10 1.25 = 1.94 dB above
# it. Bad flags: exit 2, one line, no output file.
# Usage: test_freqresp.sh AQUASIM
set -u
aquasim=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "test_freqresp: $*"; exit 1; }

"$aquasim" freqresp --noise-std 5e-6 --seed 1 --csv "$tmp/fr.csv" --svg "$tmp/fr.svg" > "$tmp/out" ||
  fail "freqresp failed"
cat "$tmp/out"
axis=$(sed -n 's/.*m, \([0-9.]*\) s of axis time.*/\1/p' "$tmp/out")
[ -n "$axis" ] || fail "no axis time line"
awk -v a="$axis" 'BEGIN { exit !(a <= 30.0) }' || fail "axis time $axis s > 30 s"
grep -q "saturated" "$tmp/out" && fail "the valve saturated"
grep -q "<svg" "$tmp/fr.svg" || fail "no SVG"
# Columns: f, cl_db, cl_deg, pl_db, pl_deg, m_cl_db, m_cl_deg, m_pl_db, m_pl_deg.
awk -F, 'NR == 1 { next }
  function abs(x) { return x < 0 ? -x : x }
  { n++; if (n == 1) f0 = $1; f1 = $1
    if (abs($2 - $6) > 0.5 || abs($3 - $7) > 5 || abs($4 - $8) > 0.5 || abs($5 - $9) > 5) {
      printf "%s Hz: measured (%s dB, %s deg; %s dB, %s deg) vs model (%s dB, %s deg; %s dB, %s deg)\n",
             $1, $2, $3, $4, $5, $6, $7, $8, $9; bad++ } }
  END { if (n < 20) { print "only " n " frequencies"; exit 1 }
        if (f0 > 1.0001 || f1 < 49.999) { print "range " f0 ".." f1 " Hz, not 1..50"; exit 1 }
        exit bad > 0 }' "$tmp/fr.csv" || fail "measured response off the model"

# A plant with 1.25x the design's Kqa: the measured plant gain is 1.94 dB
# above the model at 1 Hz (the integrator's gain is Kqa / w), within 0.1 dB.
"$aquasim" freqresp --kqa-scale 1.25 --noise-std 5e-6 --seed 1 --points 20 --csv "$tmp/k.csv" > /dev/null ||
  fail "freqresp --kqa-scale failed"
awk -F, 'NR == 2 { d = $4 - $8; if (d < 1.838 || d > 2.038) { print "Kqa x1.25: plant gain +" d " dB at 1 Hz, expected +1.94"; exit 1 } }' \
  "$tmp/k.csv" || fail "a wrong plant is not seen"

# Bad flags: exit 2, one line on stderr, no output file.
for bad in "--f-min 60" "--points 1" "--amplitude 0" "--position 0.7" "--bogus" "--model-delay 2" \
           "--position 0.4999 --amplitude 0.002"; do
  # shellcheck disable=SC2086
  "$aquasim" freqresp $bad --csv "$tmp/bad.csv" > /dev/null 2> "$tmp/err"
  rc=$?
  [ "$rc" -eq 2 ] || fail "freqresp $bad: exit $rc, expected 2"
  [ "$(wc -l < "$tmp/err")" -eq 1 ] || { cat "$tmp/err"; fail "freqresp $bad: not one line"; }
  [ ! -e "$tmp/bad.csv" ] || fail "freqresp $bad wrote the CSV"
done
echo "test_freqresp: ok"
