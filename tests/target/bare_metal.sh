# Sourced by the QEMU counting scripts (tests/target/*_cost.sh,
# supervisor_census.sh): builds a bare-metal mps2-an386 test image with the
# qemu-m4f firmware image's compiler flags (firmware/app for preset
# qemu-m4f), so the counted code is the image's code, and runs it under
# QEMU one instruction per translation block with the exec log.
# Needs arm-none-eabi-g++ and qemu-system-arm.

# bare_metal_build ROOT OUT.elf SOURCE... [-DNAME=VALUE...]
bare_metal_build() {
  local root="$1" out="$2"
  shift 2
  local inc="" d
  for d in core motion app protocol supervisor loop timing trace params ident technician; do inc="$inc -I$root/firmware/$d/include"; done
  # shellcheck disable=SC2086
  arm-none-eabi-g++ -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffp-contract=off \
    -fno-fast-math -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-unwind-tables \
    -fno-threadsafe-statics -fno-use-cxa-atexit -O3 --param=sra-max-scalarization-size-Ospeed=32 -DNDEBUG \
    -std=c++20 -ffreestanding $inc -I"$root/hal/include" -I"$root/toolchain/startup" \
    -I"$root/tests/target" -nostartfiles -specs=nano.specs -L"$root/toolchain/ld" \
    -T"$root/toolchain/ld/mps2_an386.ld" "$@" "$root/toolchain/startup/reset.cc" "$root/toolchain/startup/reset_fpu.cc" \
    "$root/toolchain/startup/vectors_mps2_an386.cc" -o "$out"
}

# bare_metal_run ELF EXEC_LOG CONSOLE_OUT TIMEOUT_S: the semihosting console
# goes to CONSOLE_OUT; a run that does not exit by itself is cut at TIMEOUT_S
# (the caller then finds its markers missing).
bare_metal_run() {
  timeout "$4" qemu-system-arm -M mps2-an386 -nographic -kernel "$1" -singlestep \
    -semihosting-config enable=on,target=native -d exec,nochain -D "$2" \
    -monitor none -serial none >"$3" 2>&1 || true
}
