#!/usr/bin/env bash
# aquasim run --pil: the same CSV (byte for byte) and the same summary as
# the host run; bad --pil/--serial input: one line, exit 2, no CSV.
# usage: test_aquasim_pil.sh AQUASIM QEMU_IMAGE.elf
set -uo pipefail
aquasim=$1 elf=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAILED: $1"; fail=1; fi; }

for scenario in short long; do
  "$aquasim" run --scenario "$scenario" --csv "$tmp/sil.csv" >"$tmp/sil.txt"
  "$aquasim" run --scenario "$scenario" --pil "$elf" --csv "$tmp/pil.csv" >"$tmp/pil.txt"
  check "cmp -s '$tmp/sil.csv' '$tmp/pil.csv'"
  check "cmp -s '$tmp/sil.txt' '$tmp/pil.txt'"
  check "[ \$(wc -l <'$tmp/pil.csv') -eq 602 ]"  # header + ticks 0..600
  echo "$scenario: $(cat "$tmp/pil.txt")"
done

# A profiled move re-targeted mid-way: generator and feedforward on the
# target, the same CSV (reference columns included) as on the host.
"$aquasim" run --start 0.25 --target 0.3 --then 0.2:0.26 --duration 0.8 --csv "$tmp/sil.csv" >"$tmp/sil.txt"
"$aquasim" run --start 0.25 --target 0.3 --then 0.2:0.26 --duration 0.8 --pil "$elf" --csv "$tmp/pil.csv" >"$tmp/pil.txt"
check "cmp -s '$tmp/sil.csv' '$tmp/pil.csv'"
check "cmp -s '$tmp/sil.txt' '$tmp/pil.txt'"
echo "move: $(head -1 "$tmp/pil.txt")"
# A streamed reference cannot cross the link: refused, exit 2, no CSV.
"$aquasim" run --sine 0.01:1 --pil "$elf" --csv "$tmp/bad.csv" 2>"$tmp/err.txt"
check "[ $? -eq 2 ] && grep -q 'SIL only' '$tmp/err.txt' && [ ! -e '$tmp/bad.csv' ]"
# The Kalman observer (issue 7), 5 um of noise: same CSV and summary.
kal=(--scenario short --duration 1 --noise-std 5e-6 --seed 4 --observer kalman)
"$aquasim" run "${kal[@]}" --csv "$tmp/sil.csv" --json "$tmp/sil.json" >"$tmp/sil.txt"
"$aquasim" run "${kal[@]}" --pil "$elf" --csv "$tmp/pil.csv" --json "$tmp/pil.json" >"$tmp/pil.txt"
check "cmp -s '$tmp/sil.csv' '$tmp/pil.csv'"
check "cmp -s '$tmp/sil.txt' '$tmp/pil.txt'"
# The summaries and command hashes agree; the settings differ in "target" only.
check "diff <(grep -v '\"settings\"' '$tmp/sil.json') <(grep -v '\"settings\"' '$tmp/pil.json') >/dev/null"
check "grep -q '\"target\": \"qemu\"' '$tmp/pil.json'"
echo "kalman 5 um: $(tail -1 "$tmp/pil.txt")"

# Supervised, faults injected (docs/supervisor.md): the device state
# machine on the image, the same CSV, summary and supervisor line.
for run in "--scenario short --fault valve-stuck@0.02 --duration 0.03" \
           "--scenario long --supervise --fault link-loss@0.02 --duration 0.075"; do
  # Both runs must succeed: a run that failed would leave the Kalman
  # block's CSVs above, which are equal, to compare.
  # shellcheck disable=SC2086
  "$aquasim" run $run --csv "$tmp/sil.csv" >"$tmp/sil.txt"
  check "[ $? -eq 0 ]"
  # shellcheck disable=SC2086
  "$aquasim" run $run --pil "$elf" --csv "$tmp/pil.csv" >"$tmp/pil.txt"
  check "[ $? -eq 0 ]"
  check "cmp -s '$tmp/sil.csv' '$tmp/pil.csv'"
  check "cmp -s '$tmp/sil.txt' '$tmp/pil.txt'"
  check "grep -q '^supervisor: ' '$tmp/pil.txt'"
  echo "supervised $run: $(tail -1 "$tmp/pil.txt")"
done

# Supervised with converters the image does not have: refused, exit 2, no CSV.
"$aquasim" run --scenario short --supervise --sensor analog --pil "$elf" --csv "$tmp/bad.csv" >/dev/null 2>"$tmp/err.txt"
check "[ $? -eq 2 ] && grep -q 'must be the ones the target reports' '$tmp/err.txt' && [ ! -e '$tmp/bad.csv' ]"

"$aquasim" run --scenario short --pil "$tmp/missing.elf" --csv "$tmp/bad.csv" 2>"$tmp/err.txt"
check "[ $? -eq 2 ]"
check "[ \$(wc -l <'$tmp/err.txt') -eq 1 ] && grep -q -- '--pil' '$tmp/err.txt'"
check "[ ! -e '$tmp/bad.csv' ]"
# Not an ELF32 ARM executable: a directory, a text file, a host (x86-64)
# executable, an ARM relocatable object (e_type 1). Each refused before QEMU
# starts: exit 2, one line naming --pil, no CSV.
mkdir "$tmp/dir.elf"
echo "not an image" >"$tmp/text.elf"
printf '\177ELF\001\001\001\000\000\000\000\000\000\000\000\000\001\000\050\000' >"$tmp/rel.elf"
for bad in "$tmp/dir.elf" "$tmp/text.elf" "$aquasim" "$tmp/rel.elf"; do
  "$aquasim" run --scenario short --pil "$bad" --csv "$tmp/bad.csv" 2>"$tmp/err.txt"
  check "[ $? -eq 2 ]"
  check "[ \$(wc -l <'$tmp/err.txt') -eq 1 ] && grep -q -- '--pil' '$tmp/err.txt'"
  check "[ ! -e '$tmp/bad.csv' ]"
done
"$aquasim" run --scenario short --pil "$tmp/dir.elf" 2>"$tmp/err.txt"
check "grep -q 'is a directory' '$tmp/err.txt'"
# --serial needs a terminal: missing, a directory, a regular file, /dev/null.
for bad in "$tmp/no-such-tty" "$tmp/dir.elf" "$tmp/text.elf" /dev/null; do
  "$aquasim" run --scenario short --serial "$bad" --csv "$tmp/bad.csv" 2>"$tmp/err.txt"
  check "[ $? -eq 2 ]"
  check "[ \$(wc -l <'$tmp/err.txt') -eq 1 ] && grep -q -- '--serial' '$tmp/err.txt'"
  check "[ ! -e '$tmp/bad.csv' ]"
done
# Both targets at once (/dev/ptmx opens as a fresh pty master, a terminal).
"$aquasim" run --scenario short --pil "$elf" --serial /dev/ptmx 2>"$tmp/err.txt"
check "[ $? -eq 2 ] && grep -q 'exclude each other' '$tmp/err.txt'"
# A target whose converters differ from the run's is refused, not run: a
# usage error (exit 2) that says what the board's converters are.
"$aquasim" run --scenario short --pil "$elf" --adc-bits 12 --csv "$tmp/bad.csv" 2>"$tmp/err.txt"
check "[ $? -eq 2 ] && grep -q \"target's converters are ADC codes\" '$tmp/err.txt' && [ ! -e '$tmp/bad.csv' ]"
check "[ \$(wc -l <'$tmp/err.txt') -eq 1 ]"
# A parameter file is not sent by a run over the link: refused before the
# target starts, one line pointing to aquasim board, exit 2, no CSV.
"$aquasim" params --kp 4000 --out "$tmp/axis.txt"
"$aquasim" run --scenario short --params "$tmp/axis.txt" --pil "$elf" --csv "$tmp/bad.csv" 2>"$tmp/err.txt"
check "[ $? -eq 2 ] && grep -q 'aquasim board params-apply --params FILE' '$tmp/err.txt' && [ ! -e '$tmp/bad.csv' ]"
check "[ \$(wc -l <'$tmp/err.txt') -eq 1 ]"

# A QEMU that dies or stops mid-run. pid_of_qemu waits (bounded) until a
# background aquasim has opened QEMU's UART pty, then names the QEMU child;
# each case must end aquasim with one line and exit 1, and leave no QEMU.
pid_of_qemu() {
  local q=""
  for _ in $(seq 1 200); do
    q=$(pgrep -P "$1" -f qemu-system-arm | head -1)
    [ -n "$q" ] && ls -l "/proc/$1/fd" 2>/dev/null | grep -q '/dev/pts/' && break
    q=""
    sleep 0.05
  done
  echo "$q"
}
for signal in KILL STOP; do
  "$aquasim" run --scenario short --pil "$elf" --duration 60 --csv "$tmp/bad.csv" >/dev/null 2>"$tmp/err.txt" &
  sim=$!
  qemu=$(pid_of_qemu "$sim")
  check "[ -n '$qemu' ]"
  [ -n "$qemu" ] || { kill "$sim"; wait "$sim"; continue; }
  start=$(date +%s%N)
  kill -"$signal" "$qemu"
  wait "$sim"
  rc=$?
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  echo "QEMU SIG$signal: aquasim exit $rc after $ms ms: $(cat "$tmp/err.txt")"
  check "[ $rc -eq 1 ] && [ \$(wc -l <'$tmp/err.txt') -eq 1 ] && [ ! -e '$tmp/bad.csv' ]"
  check "! kill -0 $qemu 2>/dev/null"
  if [ "$signal" = KILL ]; then
    # End of link reported at once, not after the 2000 ms reply timeout.
    check "[ $ms -lt 1000 ] && grep -q 'link closed' '$tmp/err.txt' && grep -q 'QEMU exited' '$tmp/err.txt'"
  else
    # The reply timeout (2000 ms; 5000 ms if QEMU stopped during hello),
    # then SIGTERM + SIGCONT and at most 1000 ms before SIGKILL.
    check "[ $ms -lt 8000 ] && grep -Eq 'within (2000|5000) ms' '$tmp/err.txt'"
  fi
done

[ $fail -eq 0 ] && echo "test_aquasim_pil: all checks passed"
exit $fail
