#!/usr/bin/env bash
# The full test run: installs missing Debian packages, builds the host and
# the Cortex-M4F presets (QEMU, STM32 analog and SSI front ends), and runs every CTest label (unit, sil, contract,
# timing, target). This is the README's test command and what .ci/run calls.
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
ctest --preset host
