#!/usr/bin/env bash
# The full test run: installs missing Debian packages, builds the host and
# the Cortex-M4F presets (QEMU, STM32 analog and SSI front ends) and the Cortex-M0 one (QEMU microbit), and runs every
# CTest label (unit, sil, contract, timing, target, docs: every command line of README.md and docs/*.md). This is the
# README's test command and what .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tests/ensure_packages.sh
cmake --preset host
cmake --build --preset host-tests  # the tools and every test binary
cmake --preset qemu-m4f
cmake --build --preset qemu-m4f
cmake --preset cortex-m4f
cmake --build --preset cortex-m4f
cmake --preset cortex-m4f-ssi
cmake --build --preset cortex-m4f-ssi
# The Cortex-M0 image (QEMU microbit, fixed-point loop; issue 20). Its
# build fails when a float routine is reachable from the tick entry; that
# failure is the ctest target_images_m0's (the run goes on, so the other
# tiers still report, and ctest then fails).
cmake --preset qemu-m0
cmake --build --preset qemu-m0 || echo "run_all: the qemu-m0 image did not build; ctest target_images_m0 reports why" >&2
ctest --preset host
# The unit and fuzz tests again under AddressSanitizer + UndefinedBehaviorSanitizer
# (build/host-asan, only the aquaservo_unit_tests target: about 6 CPU-minutes
# to build on this machine, 9 s to run).
cmake --preset host-asan
cmake --build --preset host-asan
ctest --preset host-asan
