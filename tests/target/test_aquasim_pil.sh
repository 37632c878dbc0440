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

# The Kalman observer (issue 7), 5 um of noise: same CSV and summary.
kal=(--scenario short --duration 1 --noise-std 5e-6 --seed 4 --observer kalman)
"$aquasim" run "${kal[@]}" --csv "$tmp/sil.csv" --json "$tmp/sil.json" >"$tmp/sil.txt"
"$aquasim" run "${kal[@]}" --pil "$elf" --csv "$tmp/pil.csv" --json "$tmp/pil.json" >"$tmp/pil.txt"
check "cmp -s '$tmp/sil.csv' '$tmp/pil.csv'"
check "cmp -s '$tmp/sil.txt' '$tmp/pil.txt'"
check "cmp -s '$tmp/sil.json' '$tmp/pil.json'"
echo "kalman 5 um: $(tail -1 "$tmp/pil.txt")"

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
# A target whose converters differ from the run's is refused, not run.
"$aquasim" run --scenario short --pil "$elf" --adc-bits 12 --csv "$tmp/bad.csv" 2>"$tmp/err.txt"
check "[ $? -eq 1 ] && grep -q 'differ from the target' '$tmp/err.txt' && [ ! -e '$tmp/bad.csv' ]"

[ $fail -eq 0 ] && echo "test_aquasim_pil: all checks passed"
exit $fail
