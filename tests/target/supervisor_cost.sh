#!/usr/bin/env bash
# Instructions per Supervisor::step on the Cortex-M4F (docs/supervisor.md,
# "Cost per tick"): builds tests/target/supervisor_cost.cc into a bare-metal
# mps2-an386 image with the target's flags, runs it under QEMU one
# instruction per translation block with the exec log, and counts the
# instructions executed between mark_begin() and mark_end(). Needs
# arm-none-eabi-g++, qemu-system-arm, python3. Usage: bash tests/target/supervisor_cost.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
arm-none-eabi-g++ -std=c++20 -O3 -g --param=sra-max-scalarization-size-Ospeed=32 -DNDEBUG \
  -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -fno-exceptions -fno-rtti \
  -ffp-contract=off -ffreestanding -I"$root/firmware/core/include" -I"$root/firmware/supervisor/include" \
  -I"$root/toolchain/startup" -nostartfiles -specs=nano.specs -L"$root/toolchain/ld" \
  -T"$root/toolchain/ld/mps2_an386.ld" "$root/tests/target/supervisor_cost.cc" \
  "$root/toolchain/startup/reset.cc" "$root/toolchain/startup/vectors_mps2_an386.cc" -o "$work/sc.elf"
timeout 20 qemu-system-arm -M mps2-an386 -nographic -kernel "$work/sc.elf" -singlestep \
  -d exec,nochain -D "$work/exec.log" -monitor none -serial none >/dev/null 2>&1 || true
python3 - "$work" <<'PY'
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
            if pcs[-1] == end:
                break
b = pcs.index(begin)
print("instructions from mark_begin to mark_end (one step + ~15 of harness):", len(pcs) - 1 - b)
PY
