#!/usr/bin/env bash
# aquasim's command line: bad input gets one line on stderr, exit code 2
# and no output file; good input gives the documented CSV and JSON.
set -u
sim=$(realpath "$1")
paper_doc=${2:-}  # docs/paper: must equal what `aquasim paper` writes
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
fail() { echo "FAILED: $*" >&2; fails=$((fails + 1)); }

# expect_usage_error <needle> <args...>: exit 2, one stderr line naming needle, no CSV left.
expect_usage_error() {
  local needle="$1"; shift
  rm -f "$work/out.csv"
  "$sim" "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "'$*' exited $rc, expected 2"
  [ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "'$*' printed $(wc -l <"$work/stderr") stderr lines"
  grep -q -- "$needle" "$work/stderr" || fail "'$*' error does not name $needle: $(cat "$work/stderr")"
  [ ! -e "$work/out.csv" ] || fail "'$*' left an output file"
  ls -A "$work" | grep -q '^\.aquaservo\..*\.tmp$' && fail "'$*' left a temporary file"
}

csv="$work/out.csv"
expect_usage_error "--scenario" run --scenario medium --csv "$csv"
expect_usage_error "at most one setpoint source" run --scenario short --target 0.3 --csv "$csv"
expect_usage_error "--kp" run --scenario short --kp abc --csv "$csv"
expect_usage_error "--kp" run --scenario short --kp -5 --csv "$csv"
expect_usage_error "--kp" run --scenario short --kp nan --csv "$csv"
expect_usage_error "--kp" run --scenario short --kp 1e9 --csv "$csv"
expect_usage_error "--pf" run --scenario short --pf inf --csv "$csv"
expect_usage_error "unstable" run --scenario short --kp 30000 --design discrete --csv "$csv"
# --allow-unstable: the paper's section 6 (ii) differentiator at p_f = 100 runs in SIL, says so on
# stderr and in the JSON; a target never takes it (a usage error before any link).
expect_usage_error "--allow-unstable" run --estimator differentiator --pf 100 --csv "$csv"
printf '\177ELF\001\001\001\000\000\000\000\000\000\000\000\000\002\000\050\000' >"$work/fake.elf"
expect_usage_error "simulation only" run --estimator differentiator --pf 100 --allow-unstable --pil "$work/fake.elf" --csv "$csv"
"$sim" run --estimator differentiator --pf 100 --allow-unstable --duration 1 --json "$work/unstable.json" \
  >/dev/null 2>"$work/unstable.err" || fail "run --allow-unstable failed"
grep -q "warning: --allow-unstable: .*largest |eigenvalue| 1.0115.*simulation only" "$work/unstable.err" \
  || fail "--allow-unstable does not say so on stderr: $(cat "$work/unstable.err")"
grep -q '"allow_unstable": true, "loop_stable": false, "unstable_largest_eigenvalue": 1.0114' "$work/unstable.json" \
  || fail "--allow-unstable not in the JSON"
# No setpoint flag: the short step, exactly as --scenario short.
"$sim" run --csv "$work/default.csv" >/dev/null 2>&1 || fail "run without a setpoint source failed"
"$sim" run --scenario short --csv "$work/short.csv" >/dev/null
cmp -s "$work/default.csv" "$work/short.csv" || fail "run without a setpoint source is not the short step"
expect_usage_error "--fault" run --scenario short --fault bogus@0.1 --csv "$csv"
expect_usage_error "--fault" run --scenario short --fault offset@0.1:5 --csv "$csv"
expect_usage_error "--fault" run --scenario short --fault stuck@-1 --csv "$csv"
expect_usage_error "--fault" run --scenario short --fault stuck@0.1:3 --csv "$csv"
# A fault after the run's end never acts: refused (once it indexed past the trace, exit 1).
expect_usage_error "stuck@5 acts after the run's end" run --scenario short --fault stuck@5 --csv "$csv"
expect_usage_error "acts after the run's end" run --scenario short --duration 1 --fault valve-stuck@1.001 --csv "$csv"
"$sim" run --scenario short --duration 1 --fault valve-stuck@1 >/dev/null 2>&1 || fail "a fault at the last row was refused"
expect_usage_error "--duration" run --scenario short --duration 0 --csv "$csv"
expect_usage_error "--duration" run --scenario short --duration 1e6 --csv "$csv"
expect_usage_error "--wn-scale" run --scenario short --wn-scale 0 --csv "$csv"
expect_usage_error "--observer-x0" run --scenario short --observer-x0 3 --csv "$csv"
expect_usage_error "--noise-std" run --scenario short --noise-std -1 --csv "$csv"
expect_usage_error "--seed" run --scenario short --seed -3 --csv "$csv"
expect_usage_error "--adc-bits" run --scenario short --adc-bits 4 --csv "$csv"
expect_usage_error "--estimator" run --scenario short --estimator kalman --csv "$csv"
expect_usage_error "--bogus" run --scenario short --bogus 1 --csv "$csv"
# Sensor and Kalman flags: ranges, and flags that do not apply to the choice.
expect_usage_error "--sensor" run --scenario short --sensor lvdt --csv "$csv"
expect_usage_error "--observer" run --scenario short --observer luenberger --csv "$csv"
expect_usage_error "--observer" run --scenario short --estimator differentiator --observer kalman --csv "$csv"
expect_usage_error "--oversampling" run --scenario short --sensor analog --oversampling 8 --csv "$csv"
expect_usage_error "--oversampling" run --scenario short --oversampling 4 --csv "$csv"
expect_usage_error "--adc-noise-lsb" run --scenario short --sensor analog --adc-noise-lsb 9 --csv "$csv"
expect_usage_error "--ssi-bits" run --scenario short --sensor ssi --ssi-bits 23 --csv "$csv"
expect_usage_error "--ssi-bits" run --scenario short --sensor analog --ssi-bits 25 --csv "$csv"
expect_usage_error "--ssi-code" run --scenario short --sensor ssi --ssi-code bcd --csv "$csv"
expect_usage_error "--ssi-resolution" run --scenario short --sensor ssi --ssi-resolution 1e-5 --csv "$csv"
expect_usage_error "--ssi-latency" run --scenario short --sensor ssi --ssi-latency -1 --csv "$csv"
expect_usage_error "--adc-bits" run --scenario short --sensor ssi --adc-bits 12 --csv "$csv"
expect_usage_error "--design-noise-std" run --scenario short --observer kalman --design-noise-std 1 --csv "$csv"
expect_usage_error "--design-noise-std" run --scenario short --design-noise-std 1e-5 --csv "$csv"
expect_usage_error "--disturbance" run --scenario short --observer kalman --disturbance 0 --csv "$csv"
expect_usage_error "--json" run --scenario short --json "$work/no/such/dir/s.json" --csv "$csv"
expect_usage_error "--sensor" design --sensor lvdt
expect_usage_error "--ssi-bits" design --ssi-bits 25
expect_usage_error "--kp" run --scenario short --csv "$csv" --kp
expect_usage_error "--csv" run --scenario short --csv "$work/no/such/dir/out.csv"
# Setpoint sources: moves, sines and recorded trajectories are validated
# like every other flag; a bad trajectory file names its line.
expect_usage_error "--scenario" run --scenario short --target 0.3 --csv "$csv"
expect_usage_error "--target" run --target 0.7 --csv "$csv"
expect_usage_error "--profile" run --target 0.3 --profile trapezoid --csv "$csv"
expect_usage_error "--max-velocity" run --target 0.3 --max-velocity 0 --csv "$csv"
expect_usage_error "--max-jerk" run --target 0.3 --max-jerk nan --csv "$csv"
expect_usage_error "--then" run --target 0.3 --then 0.2 --csv "$csv"
expect_usage_error "--then" run --target 0.3 --then 0.7:0.26 --duration 0.6 --csv "$csv"
expect_usage_error "--sine" run --sine 0.01 --csv "$csv"
expect_usage_error "--sine" run --sine 0.01:0 --csv "$csv"
expect_usage_error "--trajectory" run --trajectory "$work/missing.csv" --csv "$csv"
printf 't,r\n0,0.25\n0.1,0.26\n0.1,0.27\n' >"$work/t_mono.csv"
expect_usage_error "t_mono.csv:4" run --trajectory "$work/t_mono.csv" --csv "$csv"
printf '0,0.25\n0.1,0.6\n' >"$work/t_stroke.csv"
expect_usage_error "t_stroke.csv:2" run --trajectory "$work/t_stroke.csv" --csv "$csv"
printf '0,0.25\n0.1,nan\n' >"$work/t_nan.csv"
expect_usage_error "t_nan.csv:2" run --trajectory "$work/t_nan.csv" --csv "$csv"
printf '0,0.25,1\n' >"$work/t_cols.csv"
expect_usage_error "t_cols.csv:1" run --trajectory "$work/t_cols.csv" --csv "$csv"
: >"$work/t_empty.csv"
expect_usage_error "no rows" run --trajectory "$work/t_empty.csv" --csv "$csv"
# Good sources: a move's CSV adds rv,ra after the paper's columns and ends
# exactly on the target; a step keeps the paper's columns.
"$sim" run --start 0.25 --target 0.3 --then 0.3:0.27 --duration 1 --csv "$csv" >/dev/null || fail "move refused"
[ "$(head -1 "$csv")" = "t,r,y,x1,x2,x3,xh1,xh2,xh3,u,rv,ra" ] || fail "move CSV header: $(head -1 "$csv")"
[ "$(tail -1 "$csv" | cut -d, -f2)" = "0.27" ] || fail "move does not end on 0.27f: $(tail -1 "$csv" | cut -d, -f2)"
"$sim" run --start 0.25 --target 0.3 --profile step --csv "$csv" >/dev/null || fail "step refused"
[ "$(head -1 "$csv")" = "t,r,y,x1,x2,x3,xh1,xh2,xh3,u" ] || fail "step CSV header: $(head -1 "$csv")"
"$sim" run --start 0.25 --sine 0.01:1 --duration 0.2 --csv "$csv" >/dev/null || fail "sine refused"
printf 't,r\n0,0.25\n0.2,0.26\n0.4,0.26\n' >"$work/t_ok.csv"
"$sim" run --trajectory "$work/t_ok.csv" --duration 0.5 --csv "$csv" >/dev/null || fail "trajectory refused"
[ "$(sed -n 102p "$csv" | cut -d, -f2)" = "0.255" ] || fail "trajectory r at 0.1 s: $(sed -n 102p "$csv" | cut -d, -f2)"
# Not a regular file: a directory, a FIFO (stands in for a device node,
# which the rename would replace), a symlink, and an empty path. The error
# comes before the run, so nothing is printed on stdout.
mkdir -p "$work/adir"
mkfifo "$work/afifo"
touch "$work/real.csv" && ln -s "$work/real.csv" "$work/link.csv"
for bad in "$work/adir" "$work/afifo" "$work/link.csv" ""; do
  expect_usage_error "--csv" run --scenario short --csv "$bad"
  [ ! -s "$work/stdout" ] || fail "--csv '$bad': the run started before the path was refused"
  expect_usage_error "--svg" run --scenario short --svg "$bad"
done
[ -d "$work/adir" ] && [ -p "$work/afifo" ] && [ -L "$work/link.csv" ] || fail "a refused path was replaced"
rm -rf "$work/adir" "$work/afifo" "$work/link.csv" "$work/real.csv"
# Name lengths: 255 characters (NAME_MAX) work, the temporary name does not
# lengthen them; 256 are refused before the run. A read-only (mode 444)
# file is refused, not replaced.
name255=$(printf 'a%.0s' $(seq 1 251)).csv
"$sim" run --scenario short --duration 0.01 --csv "$work/$name255" >/dev/null || fail "255-character name refused"
[ -s "$work/$name255" ] || fail "255-character name not written"
rm -f "$work/$name255"
expect_usage_error "--csv" run --scenario short --csv "$work/x$name255"
echo keep >"$work/ro.csv" && chmod 444 "$work/ro.csv"
expect_usage_error "--csv" run --scenario short --csv "$work/ro.csv"
[ "$(cat "$work/ro.csv")" = keep ] || fail "a mode-444 file was replaced"
rm -f "$work/ro.csv"
# Sticky directory (like /tmp): another user's file there cannot be renamed
# over, so it is refused before the run. Needs root to play two users.
if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null; then
  chmod 711 "$work" && mkdir -m 1777 "$work/sticky" && echo theirs >"$work/sticky/theirs.csv" &&
    chmod 666 "$work/sticky/theirs.csv"
  as_nobody() { setpriv --reuid=65534 --regid=65534 --clear-groups "$sim" "$@"; }
  as_nobody run --scenario short --csv "$work/sticky/theirs.csv" >"$work/stdout" 2>"$work/stderr"
  [ $? -eq 2 ] && grep -q "sticky" "$work/stderr" && [ ! -s "$work/stdout" ] \
    || fail "sticky directory: $(cat "$work/stderr")"
  [ "$(cat "$work/sticky/theirs.csv")" = theirs ] || fail "another user's file was replaced"
  as_nobody run --scenario short --duration 0.01 --csv "$work/sticky/mine.csv" >/dev/null \
    || fail "sticky directory: a new file was refused"
  rm -rf "$work/sticky"
fi
expect_usage_error "--pf" design --pf 0
touch "$work/plain"
expect_usage_error "--out" paper --out "$work/plain/sub"
expect_usage_error "--out" paper --out "$work/plain"
rm -f "$work/plain"
expect_usage_error "unknown command" simulate
# Plain decimal numbers only: no blanks, hex or other strtod extras.
expect_usage_error "--seed" run --scenario short --seed " -1" --csv "$csv"
expect_usage_error "--duration" run --scenario short --duration 0x10 --csv "$csv"
expect_usage_error "--duration" run --scenario short --duration " 0.5" --csv "$csv"
expect_usage_error "--duration" run --scenario short --duration "$(printf '\t1')" --csv "$csv"
expect_usage_error "--kp" run --scenario short --kp 2500 --kp 100 --csv "$csv"
# Help is a flag, never a value: --csv -h / --csv --help are refused, no file.
cd "$work"
expect_usage_error "--csv" run --scenario short --csv -h
expect_usage_error "--csv" run --scenario short --csv --help
cd - >/dev/null
[ ! -e "$work/-h" ] && [ ! -e "$work/--help" ] || fail "--csv -h wrote a file"
# One file for two outputs is refused (the SVG would overwrite the CSV).
expect_usage_error "--svg" run --scenario short --csv "$csv" --svg "$csv"
expect_usage_error "--svg" run --scenario short --csv "$csv" --svg "$work/./out.csv"

# A good run: header, 601 rows for 0.6 s, shortest round-trip numbers, repeatable.
"$sim" run --scenario short --csv "$work/a.csv" >"$work/summary" || fail "good run failed"
grep -q "settling(2%)=" "$work/summary" || fail "no summary line"
[ "$(head -1 "$work/a.csv")" = "t,r,y,x1,x2,x3,xh1,xh2,xh3,u" ] || fail "bad CSV header"
[ "$(wc -l <"$work/a.csv")" -eq 602 ] || fail "expected 601 data rows"
sed -n 3p "$work/a.csv" | grep -Eq '^0\.001,0\.28,' || fail "row k=1 not t=0.001, r=0.28f as the shortest float text"
"$sim" run --scenario short --csv "$work/b.csv" >/dev/null
cmp -s "$work/a.csv" "$work/b.csv" || fail "two identical runs differ"
# --csv - : the CSV on stdout, the summary on stderr.
"$sim" run --scenario short --csv - >"$work/stdout.csv" 2>"$work/stderr.txt" || fail "--csv - failed"
cmp -s "$work/a.csv" "$work/stdout.csv" || fail "--csv - differs from --csv FILE"
grep -q "settling(2%)=" "$work/stderr.txt" || fail "--csv -: no summary on stderr"
[ ! -e "$work/-" ] && [ ! -e ./- ] || fail "--csv - wrote a file named -"
# Seeded noise: same seed, same file; another seed, another file.
"$sim" run --scenario short --noise-std 1e-6 --seed 7 --csv "$work/n1.csv" | grep -q "seed 7" || fail "seed not logged"
"$sim" run --scenario short --noise-std 1e-6 --seed 7 --csv "$work/n2.csv" >/dev/null
"$sim" run --scenario short --noise-std 1e-6 --seed 8 --csv "$work/n3.csv" >/dev/null
cmp -s "$work/n1.csv" "$work/n2.csv" || fail "same seed, different noise"
cmp -s "$work/n1.csv" "$work/n3.csv" && fail "different seeds, same noise"
# --json: one object with every documented key; the 5 um Kalman run's u std.
"$sim" run --scenario short --noise-std 5e-6 --duration 1 --observer kalman --json "$work/s.json" >/dev/null \
  || fail "json run failed"
for key in scenario estimator observer sensor noise_std_m seed design_noise_std_m design_resolution_m \
    disturbance_v_rt_hz duration_s settled settling_time_s overshoot_pct saturation_time_s final_error_m \
    max_position_est_error_m max_velocity_est_error_mps iae_velocity_est_m activity_from_s u_std_v \
    u_peak_to_peak_v valve_travel_v_per_s position_jitter_m; do
  grep -q "\"$key\":" "$work/s.json" || fail "run JSON lacks $key"
done
grep -Eq '"u_std_v": 0\.01[0-9]*,' "$work/s.json" || fail "5 um Kalman u std not 0.01x V: $(cat "$work/s.json")"
"$sim" run --scenario short --sensor ssi --observer kalman --json - 2>/dev/null | grep -q '"sensor": "ssi"' \
  || fail "--json - did not write the object to stdout"

# SVG: well-formed outline with axes labels and a legend entry.
"$sim" run --scenario long --svg "$work/a.svg" >/dev/null || fail "svg run failed"
grep -q "<svg" "$work/a.svg" && grep -q "position \[m\]" "$work/a.svg" && grep -q "u \[V\]" "$work/a.svg" \
  || fail "svg lacks axes"

# --json: settings and summary, parseable by python3's json module when present.
"$sim" run --scenario long --kp 2000 --json "$work/run.json" >/dev/null || fail "--json failed"
grep -q '"kp_v_per_m": 2000' "$work/run.json" && grep -q '"settled": true' "$work/run.json" \
  && grep -q '"command_hash": "' "$work/run.json" || fail "--json lacks keys: $(cat "$work/run.json")"
if command -v python3 >/dev/null; then python3 -m json.tool "$work/run.json" >/dev/null || fail "--json not JSON"; fi
"$sim" run --start 0.25 --target 0.3 --json "$work/move.json" >/dev/null || fail "move --json failed"
grep -q '"scenario": null' "$work/move.json" && grep -q '"kind": "move", "start_m": 0.25, "target_m": 0.3' "$work/move.json" \
  && grep -q '"max_following_error_m": ' "$work/move.json" || fail "move --json: $(head -3 "$work/move.json")"
# --json records every setting: the parameter file (path, length, FNV-1a 64 of its bytes), the
# plant model, the estimator, the setpoint source's parameters, the faults.
"$sim" params --out "$work/json.params"
h=$(python3 -c 'import sys
h=0xcbf29ce484222325
for b in open(sys.argv[1],"rb").read(): h=((h^b)*0x100000001b3)&0xffffffffffffffff
print("%016x"%h)' "$work/json.params" 2>/dev/null)
"$sim" run --params "$work/json.params" --plant nonlinear --estimator measured --start 0.25 --target 0.3 \
  --then 0.3:0.27 --max-velocity 0.05 --duration 0.6 --json "$work/set.json" >/dev/null || fail "--json --params failed"
grep -q "\"params_file\": {\"path\": \"$work/json.params\", \"bytes\": $(wc -c <"$work/json.params"), \"fnv1a64\": \"${h:-}" \
  "$work/set.json" || fail "--json lacks the parameter file and its hash: $(grep -o '"params_file[^}]*}' "$work/set.json")"
grep -q '"plant": "nonlinear"' "$work/set.json" && grep -q '"estimator": "measured"' "$work/set.json" \
  && grep -q '"max_velocity_mps": 0.05, .*"then": \[{"t_s": 0.3, "target_m": 0.27}\]' "$work/set.json" \
  || fail "--json lacks plant, estimator or the move's parameters: $(head -4 "$work/set.json")"
"$sim" run --start 0.25 --sine 0.01:2 --json - 2>/dev/null | grep -q '"kind": "sine", .*"amplitude_m": 0.01, "freq_hz": 2' \
  || fail "--json lacks the sine's parameters"
"$sim" run --scenario short --fault valve-stuck@0.02 --json - 2>/dev/null \
  | grep -q '"supervised": true, "faults": \[{"kind": "valve-stuck", "t_s": 0.02' || fail "--json lacks the faults"
if command -v python3 >/dev/null; then python3 -m json.tool "$work/set.json" >/dev/null || fail "--json --params not JSON"; fi
expect_usage_error "--json" run --scenario short --json "$work/x.csv" --csv "$work/x.csv"

# --supervise with a Kalman set (issue 18): the loop runs the set's observer
# (params::apply), so the innovation monitor is normalised by its Kalman S;
# configured from --observer's default (poles) it tripped at tick 13 here.
kalman_set="$(dirname "$(realpath "$0")")/../../docs/cylinders/table_125_water.params"
"$sim" run --params "$kalman_set" --plant nonlinear --supervise --scenario short --duration 1 \
  --csv "$work/kalman.csv" 2>/dev/null | grep -q "supervisor: no fault" \
  || fail "--supervise with a Kalman set faults: the monitor is not configured for the set's observer"

# plot: overlays CSVs of run; bad inputs refused before any output.
"$sim" run --scenario long --csv "$work/long.csv" >/dev/null
"$sim" plot "$work/a.csv" "$work/long.csv" --label short --label long --svg "$work/plot.svg" >/dev/null \
  || fail "plot failed"
grep -q ">short</text>" "$work/plot.svg" && grep -q ">long</text>" "$work/plot.svg" || fail "plot lacks the labels"
grep -q "position \[m\]" "$work/plot.svg" || fail "plot lacks axes"
expect_usage_error "--svg" plot "$work/a.csv"
expect_usage_error "CSV" plot --svg "$work/out.csv"
expect_usage_error "--label" plot "$work/a.csv" "$work/long.csv" --label one --svg "$work/out.csv"
expect_usage_error "header" plot "$work/summary" --svg "$work/out.csv"
expect_usage_error "no-such.csv" plot "$work/no-such.csv" --svg "$work/out.csv"

# The nonlinear plant and identification: bad values and inputs are usage
# errors that leave no file; a trace identifies into a parameter file.
expect_usage_error "--plant" run --scenario short --plant cubic --csv "$csv"
expect_usage_error "linear only" run --scenario short --plant nonlinear --kqa-scale 1.2 --csv "$csv"
expect_usage_error "--amplitude" identify-run --amplitude 0 --csv "$csv"
expect_usage_error "--bit-ticks" identify-run --bit-ticks 101 --csv "$csv"
expect_usage_error "--bias-ratio" identify-run --bias-ratio 0.5 --csv "$csv"
expect_usage_error "--bias-ratio" identify-run --bias 5 --bias-ratio 2 --csv "$csv"
expect_usage_error "--csv" identify --csv "$work/no-such.csv" --params-out "$csv"
head -c 200 "$work/a.csv" >"$work/cut.csv"
expect_usage_error "cut.csv" identify --csv "$work/cut.csv" --params-out "$csv"
"$sim" identify-run --noise-std 5e-6 --csv "$work/ident.csv" >/dev/null || fail "identify-run failed"
"$sim" identify --csv "$work/ident.csv" --params-out "$work/ident.params" >/dev/null || fail "identify failed"
# One sliding segment (one bias half-period): the other direction was not measured, not "0".
"$sim" identify-run --duration 2 --bias-half-ticks 2000 --csv "$work/one_seg.csv" >/dev/null
"$sim" identify --csv "$work/one_seg.csv" >"$work/one_seg.txt" || fail "identify of one segment failed"
grep -q "1 sliding segment, .*extending 0.01[0-9]* m/(s V), retracting not measured" "$work/one_seg.txt" \
  || fail "identify with one segment: $(tail -1 "$work/one_seg.txt")"
for key in plant.kqa_m_per_s_per_v plant.wn_rad_s plant.damping; do
  grep -q "^$key = " "$work/ident.params" || fail "parameter file lacks $key"
done
"$sim" run --scenario long --plant nonlinear >/dev/null || fail "run --plant nonlinear failed"

# One CSV schema, read by name (issue 17): every CSV the tools write is
# accepted by plot, and the experiments by identify; columns by name.
printf 't_s,r_m\n0,0.25\n0.2,0.3\n0.6,0.28\n' >"$work/traj.csv"
i=0
while read -r header args; do
  i=$((i + 1))
  "$sim" run $args --csv "$work/src$i.csv" >/dev/null 2>&1 || fail "run $args failed"
  [ "$(head -1 "$work/src$i.csv")" = "$header" ] || fail "run $args: header $(head -1 "$work/src$i.csv"), expected $header"
  "$sim" plot "$work/src$i.csv" --svg "$work/src$i.svg" >/dev/null || fail "plot refused the CSV of run $args"
  "$sim" identify --csv "$work/src$i.csv" >/dev/null 2>"$work/stderr"
  [ $? -ne 2 ] || fail "identify refused the CSV of run $args as input: $(cat "$work/stderr")"
done <<EOF2
t,r,y,x1,x2,x3,xh1,xh2,xh3,u --scenario short
t,r,y,x1,x2,x3,xh1,xh2,xh3,u,rv,ra --start 0.25 --target 0.3 --duration 1
t,r,y,x1,x2,x3,xh1,xh2,xh3,u,rv,ra --start 0.25 --target 0.3 --then 0.4:0.27 --duration 1
t,r,y,x1,x2,x3,xh1,xh2,xh3,u,rv,ra --start 0.25 --sine 0.01:1 --duration 1
t,r,y,x1,x2,x3,xh1,xh2,xh3,u,rv,ra --trajectory $work/traj.csv
t,r,y,x1,x2,x3,xh1,xh2,xh3,u,state,status,fault --scenario short --fault valve-stuck@0.02
EOF2
grep -q '^0.478,' "$work/src1.csv" || fail "CSV time of tick 478 is not 0.478: $(sed -n 480p "$work/src1.csv")"
"$sim" plot "$work/ident.csv" --svg "$work/ident.svg" >/dev/null || fail "plot refused the identify-run CSV"
# Columns in another order, an unknown column: read by name.
awk -F, 'BEGIN{OFS=","} {print ($1=="t"?"scope_ch9":"7"), $10, $3, $1}' "$work/ident.csv" >"$work/reordered.csv"
"$sim" identify --csv "$work/reordered.csv" >"$work/reordered.txt" || fail "identify refused reordered columns"
"$sim" identify --csv "$work/ident.csv" >"$work/ident.txt"
cmp -s "$work/reordered.txt" <(sed "s|ident.csv|reordered.csv|" "$work/ident.txt") || fail "identify by name differs from the original"
cut -d, -f1,2,4- "$work/ident.csv" >"$work/no_y.csv"
expect_usage_error "no column 'y'" identify --csv "$work/no_y.csv"
cut -d, -f2- "$work/long.csv" >"$work/no_t.csv"
expect_usage_error "no column 't'" plot "$work/no_t.csv" --svg "$work/out.csv"
# A run's CSV replays as a trajectory (its t and r columns, by name).
"$sim" run --trajectory "$work/src2.csv" --csv "$work/replay.csv" >/dev/null || fail "a run CSV refused as --trajectory"
[ "$(sed -n 500p "$work/replay.csv" | cut -d, -f2)" = "$(sed -n 500p "$work/src2.csv" | cut -d, -f2)" ] \
  || fail "the replayed reference differs at row 499"
expect_usage_error "no column 't'" run --trajectory "$work/no_t.csv"

# Out of memory (12 MB of address space; a 60 s trace needs more): one line,
# exit 1 (a run-time failure, not a usage error), never an abort.
(ulimit -v 12000; "$sim" run --scenario long --duration 60 >/dev/null 2>"$work/oom.txt"; echo $? >"$work/oom.rc")
[ "$(cat "$work/oom.rc")" -eq 1 ] && [ "$(wc -l <"$work/oom.txt")" -eq 1 ] && grep -q "out of memory" "$work/oom.txt" \
  || fail "out of memory: exit $(cat "$work/oom.rc"): $(cat "$work/oom.txt")"

# design --json carries every documented key.
"$sim" design --json >"$work/design.json" || fail "design --json failed"
for key in K Ke ctrb obsv phiA Phi Gamma Kd Ld filter_loop_eigenvalues; do
  grep -q "\"$key\":" "$work/design.json" || fail "design JSON lacks $key"
done
grep -q '"Ke": \[2064, 1353296, 220407744\]' "$work/design.json" || fail "Ke not the paper's"

# paper writes every figure and the table, creating missing parents (the
# README's out/paper on a fresh clone).
"$sim" paper --out "$work/new/paper" >/dev/null || fail "paper failed"
mv "$work/new/paper" "$work/paper"
[ "$(ls "$work/paper"/fig*.svg | wc -l)" -ge 23 ] || fail "paper wrote too few figures"
grep -q "220407744" "$work/paper/results.md" || fail "results table lacks Ke"
if [ -n "$paper_doc" ]; then
  diff -rq "$work/paper" "$paper_doc" >"$work/paper.diff" \
    || fail "docs/paper differs from aquasim paper --out (regenerate and commit it): $(head -3 "$work/paper.diff")"
fi

# Parameter files: the defaults written by `aquasim params` give the
# identical design; flags override the file; bad files and refused designs
# are one line, exit 2.
"$sim" params --out "$work/p.txt" || fail "params --out failed"
"$sim" params | cmp -s - "$work/p.txt" || fail "params stdout and --out differ"
grep -q '^plant.kqa_m_per_s_per_v = 0.01$' "$work/p.txt" && grep -q '^plant.wn_rad_s = 180$' "$work/p.txt" \
  && grep -q '^plant.damping = 0.1$' "$work/p.txt" || fail "pinned plant keys missing"
"$sim" design --json >"$work/d0.json"
"$sim" design --params "$work/p.txt" --json >"$work/d1.json" || fail "design --params failed"
cmp -s "$work/d0.json" "$work/d1.json" || fail "design from the default file differs from the built-in design"
sed 's/^design.kp_v_per_m = .*/design.kp_v_per_m = 4000/' "$work/p.txt" >"$work/p4000.txt"
"$sim" design --params "$work/p4000.txt" --json | grep -q '"kp_v_per_m": 4000,' || fail "file Kp not used"
"$sim" design --kp 5000 --params "$work/p4000.txt" --json | grep -q '"kp_v_per_m": 5000,' || fail "--kp does not override the file"
"$sim" design --wn-scale 1.2 --json | grep -q '"wn_rad_s": 216' || fail "--wn-scale not applied"
printf 'plant.wn_rad_s = 180\nplant.bogus = 1\n' >"$work/bad1.txt"
expect_usage_error "bad1.txt:2: unknown key 'plant.bogus'" design --params "$work/bad1.txt"
printf 'plant.wn_rad_s = 180\nplant.wn_rad_s = 190\n' >"$work/bad2.txt"
expect_usage_error "bad2.txt:2: duplicate key" design --params "$work/bad2.txt"
printf '# c\nplant.damping = 7\n' >"$work/bad3.txt"
expect_usage_error "bad3.txt:2: plant.damping = '7'.*accepted: 0.005 to 2" run --scenario short --params "$work/bad3.txt" --csv "$csv"
expect_usage_error "--params" design --params "$work/no-such-file.txt"
# Inputs that are not text files: a directory (once read as an empty file,
# exit 0), a device (/dev/zero once hung the read) and a NUL byte (once cut
# the error line) are one line, exit 2; a pipe (<(...)) is read.
mkdir -p "$work/adir"
expect_usage_error "adir: is a directory" design --params "$work/adir"
expect_usage_error "/dev/zero: is a device" design --params /dev/zero
expect_usage_error "/dev/zero: is a device" run --trajectory /dev/zero --csv "$csv"
expect_usage_error "adir: is a directory" run --trajectory "$work/adir" --csv "$csv"
printf 'plant.wn_rad_s = 180\nplant.da\0mping = 0.1\n' >"$work/nul.txt"
expect_usage_error "nul.txt:2: a NUL byte" design --params "$work/nul.txt"
"$sim" design --params <("$sim" params) --json | cmp -s - "$work/d0.json" || fail "a parameter file from a pipe differs"
expect_usage_error "design refused: the closed loop with the filtered differentiator" design --estimator differentiator --pf 100
expect_usage_error "design refused: a feedback or observer pole lies beyond the Nyquist" design --params <(sed 's/^design.observer_pole3_rad_s = .*/design.observer_pole3_rad_s = -5000/' "$work/p.txt")
expect_usage_error "--kp" design --kp 0
# A run from the default file is the run without it, byte for byte; a
# valve wired reversed (sign -1 in the file, the simulated plant reversed
# to match) gives the same positions.
"$sim" run --scenario long --csv "$work/r0.csv" >/dev/null
"$sim" run --scenario long --params "$work/p.txt" --csv "$work/r1.csv" >/dev/null || fail "run --params failed"
cmp -s "$work/r0.csv" "$work/r1.csv" || fail "run from the default file differs from the default run"
sed 's/^valve.sign = .*/valve.sign = -1/' "$work/p.txt" >"$work/rev.txt"
"$sim" run --scenario long --params "$work/rev.txt" --csv "$work/r2.csv" >/dev/null || fail "run reversed failed"
cut -d, -f1-9 "$work/r0.csv" | cmp -s - <(cut -d, -f1-9 "$work/r2.csv") || fail "reversed valve changes the motion"
sed 's/^limits.soft_max_m = .*/limits.soft_max_m = 0.27/' "$work/p.txt" >"$work/soft.txt"
expect_usage_error "target 0.28 m > limits.soft_max_m 0.27 m" run --scenario long --params "$work/soft.txt" --csv "$csv"

# Issue 18: the design check with the valve and the 1-tick delay names its
# reason in one line, exit 2, for design and run --params alike; the
# defaults scale to the plant, the paper's poles forced on a slow plant do not.
printf 'plant.kqa_m_per_s_per_v = 0.005\nplant.wn_rad_s = 60\nplant.damping = 0.2\nsensor.noise_std_m = 5e-6\n' >"$work/slow.txt"
"$sim" design --params "$work/slow.txt" | grep -q '^verdict: design accepted$' || fail "slow plant with the defaults refused"
"$sim" design --params "$work/slow.txt" | grep -q '^  Kp 1666.67 V/m (default' || fail "default Kp of the slow plant not shown"
{ cat "$work/slow.txt"
  printf 'design.kp_v_per_m = 2500\ndesign.feedback_pole1_rad_s = -100\ndesign.feedback_pole2_rad_s = -300\n'
  printf 'design.feedback_pole3_rad_s = 0\ndesign.observer_pole1_rad_s = -600\n'
  printf 'design.observer_pole2_rad_s = -700\ndesign.observer_pole3_rad_s = -800\n'; } >"$work/forced.txt"
"$sim" design --params "$work/forced.txt" 2>/dev/null | grep -q '^  feedback poles -100 (given), -300 (given), 0 (given)' \
  || fail "given poles not marked"
expect_usage_error "design refused: the slowest closed-loop pole decays at 1.531 rad/s, below check.min_dominant_per_wn x reach = 0.04 x 60" \
  design --params "$work/forced.txt"
expect_usage_error "^aquasim run: error: --params: design refused: the slowest closed-loop pole decays at 1.531 rad/s" \
  run --scenario short --params "$work/forced.txt" --csv "$csv"
printf 'valve.bandwidth_hz = 5\n' >"$work/v5.txt"
expect_usage_error "design refused: the gain margin 1.68 dB at 15.74 rad/s is below check.min_gain_margin_db = 4 dB (with the 5 Hz valve" \
  design --params "$work/v5.txt"
expect_usage_error "design refused: the gain margin 1.68 dB" run --scenario short --params "$work/v5.txt" --csv "$csv"
printf 'valve.bandwidth_hz = 50\n' >"$work/v50.txt"
expect_usage_error "design refused: the phase margin 29.2 deg" design --params "$work/v50.txt"
printf 'sensor.noise_std_m = 1e-5\n' >"$work/n10.txt"
expect_usage_error "design refused: the valve noise 1.4 V rms at sensor.noise_std_m = 1e-05 m" design --params "$work/n10.txt"
printf 'valve.bandwidth_hz = 100\n' >"$work/v100.txt"
"$sim" design --params "$work/v100.txt" | grep -q '^verdict: design accepted$' || fail "100 Hz valve refused"
"$sim" run --scenario short --params "$work/v100.txt" --csv "$work/v100.csv" >/dev/null || fail "run with a 100 Hz valve failed"
cmp -s "$work/r0.csv" "$work/v100.csv" && fail "the 100 Hz valve does not change the run"
printf 'valve.bandwidth_hz = 5\ncheck.min_gain_margin_db = 1\ncheck.min_phase_margin_deg = 10\ncheck.min_dominant_per_wn = 0\n' >"$work/v5ok.txt"
"$sim" design --params "$work/v5ok.txt" >/dev/null || fail "check.* limits do not override"
expect_usage_error "check.min_gain_margin_db = 'x'" design --params <(printf 'check.min_gain_margin_db = x\n')

# The commissioning guide's reference table is the generated one.
doc="$(dirname "$0")/../../docs/commissioning.md"
sed -n '/^<!-- BEGIN aquasim params --reference -->$/,/^<!-- END aquasim params --reference -->$/p' "$doc" \
  | sed '1d;$d' | cmp -s - <("$sim" params --reference) || fail "docs/commissioning.md reference table is stale"

# Issue 20: --arithmetic. A design beyond the fixed-point format is a usage
# error (no CSV written), so is double with a target (fixed with --pil
# must match the image: tests/target); fixed and double runs
# differ from float and from each other, and name their arithmetic.
expect_usage_error "^aquasim run: error: --arithmetic fixed: this design's signal bounds exceed the Q22.41 format" \
  run --arithmetic fixed --observer kalman --noise-std 1e-9 --disturbance 10 --csv "$work/fx_refused.csv"
[ -e "$work/fx_refused.csv" ] && fail "a refused fixed-point run wrote its CSV"
expect_usage_error "^aquasim run: error: --arithmetic double: SIL only" \
  run --arithmetic double --pil "$work/fake.elf" --csv "$csv"
for a in float fixed double; do
  "$sim" run --arithmetic "$a" --csv "$work/ar_$a.csv" >/dev/null 2>&1 || fail "--arithmetic $a failed"
done
cmp -s "$work/ar_float.csv" "$work/ar_fixed.csv" && fail "--arithmetic fixed gives the float trace"
cmp -s "$work/ar_fixed.csv" "$work/ar_double.csv" && fail "--arithmetic fixed gives the double trace"
"$sim" run --arithmetic fixed --json - 2>/dev/null | grep -q '"arithmetic": "fixed"' || fail "JSON lacks the arithmetic"
"$sim" design --arithmetic fixed | grep -q '^fixed point: every design fits the format$' || fail "design --arithmetic fixed"

echo "test_cli: $fails failed"
[ "$fails" -eq 0 ]
