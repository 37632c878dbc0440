#!/usr/bin/env bash
# Instructions the trace capture adds to a supervised tick on the
# Cortex-M4F (docs/supervisor.md, "Trace capture"): builds
# tests/target/trace_cost.cc into a bare-metal mps2-an386 image with the
# qemu-m4f image's flags, runs it under QEMU one instruction per
# translation block with the exec log, and counts the instructions between
# mark_begin() and mark_end() (less the markers' own two). Needs arm-none-eabi-g++,
# qemu-system-arm, python3. Usage: bash tests/target/trace_cost.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# The image's flags (firmware/app for preset qemu-m4f), so the counts are
# the image's code; with semihosting on, semi::exit() ends the run.
# shellcheck source=tests/target/bare_metal.sh
source "$root/tests/target/bare_metal.sh"
bare_metal_build "$root" "$work/tc.elf" "$root/tests/target/trace_cost.cc"
bare_metal_run "$work/tc.elf" "$work/exec.log" /dev/null 20
python3 - "$work" <<'PY'
import re, subprocess, sys
work = sys.argv[1]
nm = subprocess.run(['arm-none-eabi-nm', work + '/tc.elf'], capture_output=True, text=True).stdout
addr = lambda name: int([l for l in nm.splitlines() if l.endswith(' ' + name)][0].split()[0], 16)
begin, end = addr('mark_begin'), addr('mark_end')
pcs = [int(m.group(1), 16) for m in (re.search(r'Trace [^\[]*\[[0-9a-f]+/([0-9a-f]+)/', l) for l in open(work + '/exec.log')) if m]
names = ["idle (not armed or frozen)", "armed, recording a tick", "the trigger tick (fault)",
         "timing snapshot request (main context)"]
# The first three go through the harness's tick(); the snapshot request is called directly.
harness = " (incl. the harness's call of tick() and its return, ~3)"
i = 0
for k, n in enumerate(names):
    b = pcs.index(begin, i)
    e = pcs.index(end, b)
    print(f"{n}: {e - b - 2} instructions" + (harness if k < 3 else ""))
    i = e
PY
