#!/usr/bin/env bash
# Builds the target images (presets cortex-m4f, cortex-m4f-ssi, qemu-m4f; or the
# presets given after the source dir, e.g. qemu-m0) from the
# source tree given as $1. Used as the CTest fixture of the target tests,
# so `ctest -L target` always tests images built from this source.
set -euo pipefail
src=${1:?usage: build_images.sh SOURCE_DIR [PRESET...]}
shift
presets=("$@")
[ ${#presets[@]} -gt 0 ] || presets=(cortex-m4f cortex-m4f-ssi qemu-m4f)
cd "$src"
bash tests/ensure_packages.sh
for preset in "${presets[@]}"; do
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" >"build/$preset/build.log" 2>&1 || {
    cat "build/$preset/build.log" >&2
    echo "build_images: $preset failed" >&2
    exit 1
  }
  # text/data/bss of the image (the link's --print-memory-usage is in build.log)
  arm-none-eabi-size build/"$preset"/bin/*.elf | sed "s/^/$preset: /"
done
