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
python3 - "$work" "${1:-0}" <<'PY'
import re, subprocess, sys
work = sys.argv[1]
nm = subprocess.run(['arm-none-eabi-nm', work + '/sc.elf'], capture_output=True, text=True).stdout
addr = lambda name: int([l for l in nm.splitlines() if l.endswith(' ' + name)][0].split()[0], 16)
begin, end = addr('mark_begin'), addr('mark_end')
pcs = []
with open(work + '/exec.log') as f:
    for line in f:
        m = re.search(r'Trace [^\[]*\[[0-9a-f]+/([0-9a-f]+)/', line)
        if m:
            pcs.append(int(m.group(1), 16))
# Instructions strictly between entering mark_begin and entering mark_end,
# less mark_begin's own body (bx lr) and the call of mark_end: what remains
# is sup_step() with its call and the store of its result.
names = ["quiet ACTIVE tick", "quiet DISABLED tick", "ACTIVE tick, step under way", "fault tick (open wire)", "baseline"]
counts, i = [], 0
while len(counts) < len(names):
    b = pcs.index(begin, i)
    e = pcs.index(end, b)
    counts.append(e - b - 2)
    i = e
base = counts[-1]
print(f"Supervisor::step on the Cortex-M4F, instructions (empty-call baseline of {base} subtracted):")
for n, c in zip(names[:-1], counts[:-1]):
    print(f"  {n}: {c - base}")
limit = int(sys.argv[2]) if len(sys.argv) > 2 else 0
if limit and counts[0] - base > limit:
    print(f"FAIL: the quiet ACTIVE tick takes {counts[0] - base} > {limit} instructions")
    sys.exit(1)
PY
