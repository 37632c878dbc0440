#!/usr/bin/env bash
# aquasim identify-run --pil: the experiment on the QEMU image writes the
# SIL run's CSV and report byte for byte; bad target flags: one line,
# exit 2, no CSV; aquasim board's ident actions answer.
# usage: test_aquasim_ident_pil.sh AQUASIM QEMU_IMAGE.elf
set -uo pipefail
aquasim=$1 elf=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAILED: $1"; fail=1; fi; }

run=(identify-run --duration 0.5 --noise-std 5e-6 --seed 3 --amplitude 0.5 --bit-ticks 4)
"$aquasim" "${run[@]}" --csv "$tmp/sil.csv" >"$tmp/sil.txt"
check "[ $? -eq 0 ]"
"$aquasim" "${run[@]}" --pil "$elf" --csv "$tmp/pil.csv" >"$tmp/pil.txt"
check "[ $? -eq 0 ]"
check "cmp -s '$tmp/sil.csv' '$tmp/pil.csv'"
check "cmp -s '$tmp/sil.txt' '$tmp/pil.txt'"
check "[ \$(wc -l <'$tmp/pil.csv') -eq 502 ]"  # header + ticks 0..500
echo "identify-run --pil: $(tail -1 "$tmp/pil.txt")"

# One target per run; a missing image: usage errors before QEMU starts.
"$aquasim" identify-run --pil "$elf" --serial /dev/tty --csv "$tmp/bad.csv" 2>"$tmp/err.txt"
check "[ $? -eq 2 ] && [ \$(wc -l <'$tmp/err.txt') -eq 1 ] && [ ! -e '$tmp/bad.csv' ]"
"$aquasim" identify-run --pil "$tmp/missing.elf" --csv "$tmp/bad.csv" 2>"$tmp/err.txt"
check "[ $? -eq 2 ] && grep -q -- '--pil' '$tmp/err.txt' && [ ! -e '$tmp/bad.csv' ]"
# The bench actions on the QEMU image: it has no ticks of its own and
# stays in INIT, so a start is refused with the state; status answers.
out=$("$aquasim" board ident-status ident-start --pil "$elf" 2>&1); rc=$?
echo "$out"
check "[ $rc -eq 1 ]"
check "grep -q '^identification idle: 0 of 0 ticks' <<<\"\$out\""
check "grep -q 'refused the identification start: not allowed in the device.s present state (detail 8)' <<<\"\$out\""
"$aquasim" board ident-start --ident-seconds 0.05 --pil "$elf" 2>"$tmp/err.txt"
check "[ $? -eq 2 ] && grep -q -- '--ident-seconds' '$tmp/err.txt'"
exit $fail
