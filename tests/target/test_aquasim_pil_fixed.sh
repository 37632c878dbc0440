#!/usr/bin/env bash
# The Cortex-M0 image (qemu-m0, QEMU microbit) runs the fixed-point loop:
# `aquasim run --arithmetic fixed --pil IMAGE` must give the CSV of the
# fixed-point SIL run byte for byte (issue 20) on the paper's short and
# long steps, the Kalman observer at 5 um of noise, a re-targeted profiled
# move and two supervised fault runs, each at least 601 ticks. A run whose
# arithmetic is not the image's is refused (exit 2, one line, no CSV).
# GROUP: steps (short, long, Kalman) or moves (the move, the faults and
# the refusals), so that each ctest stays under half a minute.
# usage: test_aquasim_pil_fixed.sh AQUASIM M0_IMAGE.elf M4F_IMAGE.elf GROUP
set -uo pipefail
aquasim=$1 elf=$2 m4f=$3 group=$4
case "$group" in steps|moves) ;; *) echo "test_aquasim_pil_fixed: GROUP must be steps or moves, not '$group'" >&2; exit 2;; esac
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAILED: $1"; fail=1; fi; }

# name, then the run's flags
same() {
  local name=$1
  shift
  "$aquasim" run "$@" --arithmetic fixed --csv "$tmp/sil.csv" >"$tmp/sil.txt"
  check "[ $? -eq 0 ]"
  "$aquasim" run "$@" --arithmetic fixed --pil "$elf" --csv "$tmp/pil.csv" >"$tmp/pil.txt"
  check "[ $? -eq 0 ]"
  local same=identical
  cmp -s "$tmp/sil.csv" "$tmp/pil.csv" || { same=DIFFERENT; echo "FAILED: $name: the CSVs differ"; fail=1; }
  local rows
  rows=$(wc -l <"$tmp/pil.csv")
  check "[ $rows -ge 602 ]"  # header + at least ticks 0..600
  echo "$name: $((rows - 1)) ticks, CSV $same; $(tail -1 "$tmp/pil.txt")"
  rm -f "$tmp/sil.csv" "$tmp/pil.csv"
}

if [ "$group" = steps ]; then
  same "short step" --scenario short
  same "long step" --scenario long
  same "kalman 5 um" --scenario short --duration 1 --noise-std 5e-6 --seed 4 --observer kalman
else
  same "profiled move" --start 0.25 --target 0.3 --then 0.2:0.26 --duration 0.8
  same "supervised valve-stuck" --scenario short --fault valve-stuck@0.02 --duration 0.6
  same "supervised link-loss" --scenario long --supervise --fault link-loss@0.02 --duration 0.6
fi

# The image's arithmetic only: float against the M0, fixed against the
# M4F image, double against any image.
[ "$group" = moves ] && for bad in "--pil $elf" "--arithmetic fixed --pil $m4f" "--arithmetic double --pil $elf"; do
  # shellcheck disable=SC2086
  "$aquasim" run --scenario short $bad --csv "$tmp/bad.csv" >"$tmp/out.txt" 2>"$tmp/err.txt"
  rc=$?
  check "[ $rc -eq 2 ] && [ ! -e '$tmp/bad.csv' ] && [ \$(wc -l <'$tmp/err.txt') -eq 1 ] && grep -q -- '--arithmetic' '$tmp/err.txt'"
  echo "refused ($bad): $(cat "$tmp/err.txt")"
done

if [ $fail -ne 0 ]; then echo "test_aquasim_pil_fixed: FAILED"; exit 1; fi
echo "test_aquasim_pil_fixed $group: all checks passed"
