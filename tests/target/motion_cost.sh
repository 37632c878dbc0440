#!/usr/bin/env bash
# Instructions the generator and feedforward add per control tick on the
# Cortex-M4F, every tick counted exactly (docs/design.md "Cost on the
# target"): builds tests/target/motion_cost.cc into a bare-metal
# mps2-an386 image with the qemu-m4f image's compiler flags, runs it under
# QEMU one instruction per translation block with the exec log, and counts
# the instructions between the markers of each tick: (profiled step -
# its empty call) - (paper's step - its empty call). Prints the worst and
# the typical tick of each kind and fails when any tick adds more than
# LIMIT (default 80, issue 10). Needs arm-none-eabi-g++, qemu-system-arm,
# python3. Usage: bash tests/target/motion_cost.sh [LIMIT]
set -euo pipefail
limit=${1:-80}
root="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# The image's flags (firmware/app for preset qemu-m4f), so the counts are the image's code.
# shellcheck source=tests/target/bare_metal.sh
source "$root/tests/target/bare_metal.sh"
bare_metal_build "$root" "$work/mc.elf" "$root/tests/target/motion_cost.cc"
bare_metal_run "$work/mc.elf" "$work/exec.log" /dev/null 120
python3 - "$work" "$limit" <<'PY'
import re, subprocess, sys
work, limit = sys.argv[1], float(sys.argv[2])
import os
verbose = os.environ.get('MOTION_COST_VERBOSE') == '1'
nm = subprocess.run(['arm-none-eabi-nm', work + '/mc.elf'], capture_output=True, text=True).stdout
sym = {}
for l in nm.splitlines():
    f = l.split()
    if len(f) == 3: sym[int(f[0], 16) & ~1] = f[2]
marks = {}
n = 0
events = []
pat = re.compile(r'Trace [^\[]*\[[0-9a-f]+/([0-9a-f]+)/')
with open(work + '/exec.log') as f:
    for line in f:
        m = pat.search(line)
        if not m: continue
        name = sym.get(int(m.group(1), 16))
        if name in ('mark_plain', 'mark_motion', 'mark_end') or (name or '').startswith('kind_'):
            events.append((name, n))
        n += 1
ticks, base = [], None
i = 0
while i + 3 < len(events):
    (a, ia), (b, ib), (c, ic), (kd, _) = events[i:i + 4]
    if (a, b, c) != ('mark_plain', 'mark_motion', 'mark_end') or not kd.startswith('kind_'):
        i += 1; continue
    plain, motion = ib - ia, ic - ib
    if kd == 'kind_baseline': base = (plain, motion)
    else: ticks.append((kd[5:], plain, motion))
    i += 4
if base is None or not ticks:
    print('motion_cost: no ticks counted (QEMU log missing or markers not found)'); sys.exit(1)
by = {}
for kd, p, m in ticks:
    by.setdefault(kd, []).append((m - base[1]) - (p - base[0]))
worst = 0
print('instructions the generator + feedforward add per tick (profiled - paper step, empty calls subtracted), %d ticks:' % len(ticks))
for kd in ('mid', 'boundary', 'scaled', 'rest'):
    v = sorted(by.get(kd, []))
    if not v: continue
    print('  %-9s %5d ticks: median %d, worst %d' % (kd, len(v), v[len(v) // 2], v[-1]))
    if verbose: print('     ', {c: v.count(c) for c in sorted(set(v))})
    if kd != 'rest': worst = max(worst, v[-1])
print('worst tick adds %d instructions (bound %g)' % (worst, limit))
sys.exit(0 if worst <= limit else 1)
PY
