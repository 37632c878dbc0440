# CMake toolchain file: bare-metal Cortex-M0 (ARMv6-M, no FPU, soft-float
# ABI) with Debian's arm-none-eabi-gcc and newlib-nano.
#
# Used by the preset qemu-m0 (QEMU microbit: nRF51822, 16 MHz, 256 KiB
# flash, 16 KiB RAM). The board is chosen with AQUASERVO_TARGET_BACKEND
# (qemu_microbit), which brings its startup objects and linker script.
# The flags mirror the Cortex-M4F file (arm-none-eabi-cortex-m4f.cmake);
# only the core and the float ABI differ: any float operation left in the
# image becomes a libgcc soft-float call (__aeabi_fadd, ...), which the
# build's tick-path check (AQUASERVO_TICK_NO_FLOAT) finds.

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_CROSSCOMPILING ON)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy for the target")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size for the target")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "nm for the target")
set(CMAKE_OBJDUMP arm-none-eabi-objdump CACHE FILEPATH "objdump for the target")

# The compiler cannot link a test program without our startup code.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(AQUASERVO_CPU_FLAGS "-mcpu=cortex-m0 -mthumb -mfloat-abi=soft")
# -ffp-contract=off and no fast-math as on every toolchain: design code
# (double, at configure time) rounds as on the host. -fstack-usage and
# -fcallgraph-info feed the stack budget test (tests/target).
set(AQUASERVO_COMMON_FLAGS
    "${AQUASERVO_CPU_FLAGS} -ffp-contract=off -fno-fast-math -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su")

set(CMAKE_C_FLAGS_INIT "${AQUASERVO_COMMON_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT
    "${AQUASERVO_COMMON_FLAGS} -fno-exceptions -fno-rtti -fno-unwind-tables -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${AQUASERVO_CPU_FLAGS}")
# -O2, not the M4F's -O3: the image must fit 256 KiB of flash beside the
# configure-time soft-double design code, and the Cortex-M0 has no FPU
# registers for the scalar-replacement limit to matter.
set(AQUASERVO_TARGET_OPT "-O2 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "${AQUASERVO_TARGET_OPT}" CACHE STRING "Release flags of the target image")
set(CMAKE_CXX_FLAGS_RELEASE "${AQUASERVO_TARGET_OPT}" CACHE STRING "Release flags of the target image")

# Our own reset handler and vector table; newlib-nano for memcpy and the
# libgcc helpers (64-bit division, soft double for the design). No heap.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${AQUASERVO_CPU_FLAGS} -nostartfiles --specs=nano.specs -Wl,--gc-sections -Wl,--print-memory-usage")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
