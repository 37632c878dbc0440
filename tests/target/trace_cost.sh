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
python3 - "$root" "$work" <<'PY'
import sys
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, sys.argv[1] + '/tests/target')
from marker_spans import spans
names = ["idle (not armed or frozen)", "armed, recording a tick", "the trigger tick (fault)",
         "timing snapshot request (main context)"]
counts = spans(sys.argv[2] + '/tc.elf', sys.argv[2] + '/exec.log', len(names), 'trace_cost')
# The first three go through the harness's tick(); the snapshot request is called directly.
harness = " (incl. the harness's call of tick() and its return, ~3)"
for k, (n, c) in enumerate(zip(names, counts)):
    print(f"{n}: {c} instructions" + (harness if k < 3 else ""))
PY
