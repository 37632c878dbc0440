#!/usr/bin/env bash
# Census of the whole supervised tick's cost on the Cortex-M4F over
# closed-loop scenarios, every tick counted exactly (docs/supervisor.md,
# "Cost per tick"): builds tests/target/supervisor_census.cc (plant,
# loop::ControlLoop with supervisor, controller and profiled moves, the
# trace ring, and scenarios in one bare-metal mps2-an386 image) with the
# qemu-m4f image's flags, runs it under QEMU one instruction per block with
# the exec log, and counts the instructions between mark_begin() and
# mark_end() around each tick, less an empty call of the same shape.
# Prints per tick class (quiet, moving, setpoint change, state transition,
# fault taken, other) the count, median, p99 and maximum, and the worst
# tick. Exit 1 when a scenario did not do what it was built to show, or
# when any tick takes more than LIMIT instructions (0: report only).
# Usage: bash tests/target/supervisor_census.sh [LIMIT]   (in the
# environment SEED=n: the noise seed, default 1; NOISE_UM=n: the sensor
# noise standard deviation, 1..10 um, default 5, the monitors configured
# for it). Needs arm-none-eabi-g++, qemu-system-arm, python3.
set -euo pipefail
limit=${1:-0}
seed=${SEED:-1}
noise_um=${NOISE_UM:-5}
if ! [[ "$limit" =~ ^[0-9]+$ ]]; then echo "supervisor_census: LIMIT must be an instruction count >= 0 (0: report only), not '$limit'" >&2; exit 2; fi
if ! [[ "$seed" =~ ^[0-9]+$ ]] || (( seed < 1 || seed > 4294967295 )); then echo "supervisor_census: SEED must be 1..4294967295, not '$seed'" >&2; exit 2; fi
if ! [[ "$noise_um" =~ ^[0-9]+$ ]] || (( noise_um < 1 || noise_um > 10 )); then echo "supervisor_census: NOISE_UM must be 1..10 (um), not '$noise_um'" >&2; exit 2; fi
root="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# shellcheck source=tests/target/bare_metal.sh
source "$root/tests/target/bare_metal.sh"
bare_metal_build "$root" "$work/census.elf" "-DCENSUS_SEED=${seed}u" "-DCENSUS_NOISE_UM=${noise_um}" "$root/tests/target/supervisor_census.cc"
bare_metal_run "$work/census.elf" "$work/exec.log" "$work/console.txt" 600
python3 "$root/tests/target/supervisor_census.py" "$work/census.elf" "$work/exec.log" "$work/console.txt" "$limit"
