#!/usr/bin/env bash
# Instructions per Supervisor::step on the Cortex-M4F (docs/supervisor.md,
# "Cost per tick"): builds tests/target/supervisor_cost.cc into a bare-metal
# mps2-an386 image with the qemu-m4f image's flags, runs it under QEMU one
# instruction per translation block with the exec log, and counts the
# instructions executed between mark_begin() and mark_end(), less those of
# an empty call of the same shape. Needs arm-none-eabi-g++,
# qemu-system-arm, python3. Usage: bash tests/target/supervisor_cost.sh [LIMIT]
# (exit 1 when the quiet ACTIVE tick takes more than LIMIT instructions).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# The image's flags (firmware/app for preset qemu-m4f), so the counts are the image's code.
# shellcheck source=tests/target/bare_metal.sh
source "$root/tests/target/bare_metal.sh"
bare_metal_build "$root" "$work/sc.elf" "$root/tests/target/supervisor_cost.cc"
bare_metal_run "$work/sc.elf" "$work/exec.log" /dev/null 60
python3 - "$root" "$work" "${1:-0}" <<'PY'
import sys
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, sys.argv[1] + '/tests/target')
from marker_spans import spans
# What remains of each measured span is sup_step() with its call and the
# store of its result.
names = ["quiet ACTIVE tick", "quiet DISABLED tick", "ACTIVE tick, step under way", "fault tick (open wire)", "baseline"]
counts = spans(sys.argv[2] + '/sc.elf', sys.argv[2] + '/exec.log', len(names), 'supervisor_cost')
base = counts[-1]
print(f"Supervisor::step on the Cortex-M4F, instructions (empty-call baseline of {base} subtracted):")
for n, c in zip(names[:-1], counts[:-1]):
    print(f"  {n}: {c - base}")
limit = int(sys.argv[3])
if limit and counts[0] - base > limit:
    print(f"FAIL: the quiet ACTIVE tick takes {counts[0] - base} > {limit} instructions")
    sys.exit(1)
PY
