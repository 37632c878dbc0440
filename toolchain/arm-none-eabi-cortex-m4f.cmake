# CMake toolchain file: bare-metal Cortex-M4F (ARMv7E-M, FPv4-SP-D16, hard
# float ABI) with Debian's arm-none-eabi-gcc and newlib-nano.
#
# Used by the presets cortex-m4f (STM32F407 board) and qemu-m4f (QEMU
# mps2-an386). The board itself is chosen with AQUASERVO_TARGET_BACKEND;
# each backend brings its own startup objects and linker script.

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_CROSSCOMPILING ON)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy for the target")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size for the target")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "nm for the target")

# The compiler cannot link a test program without our startup code, so
# CMake's compiler check builds a static library instead.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(AQUASERVO_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
# -ffp-contract=off: no fused multiply-add, so each float operation rounds
# exactly as on the host. -fstack-usage/-fcallgraph-info feed the stack
# budget test (tests/target).
set(AQUASERVO_COMMON_FLAGS
    "${AQUASERVO_CPU_FLAGS} -ffp-contract=off -fno-fast-math -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su")

set(CMAKE_C_FLAGS_INIT "${AQUASERVO_COMMON_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT
    "${AQUASERVO_COMMON_FLAGS} -fno-exceptions -fno-rtti -fno-unwind-tables -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${AQUASERVO_CPU_FLAGS}")
# Release image: -O3, because at -O2 GCC 12 keeps the fixed 3-iteration
# loops of the 3x3 observer as loops; and a scalar-replacement limit of 32
# bytes, so the 3-vectors and the 16-byte command stay in FPU registers
# instead of being copied through the stack. Observer step under QEMU:
# 122 instructions at -O2, 94 at -O3, 81 with both (docs/target.md).
# Optimisation only: the float operations and their order are unchanged.
# Cached here because CMake would append its own flags to *_RELEASE_INIT.
set(AQUASERVO_TARGET_OPT "-O3 --param=sra-max-scalarization-size-Ospeed=32 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "${AQUASERVO_TARGET_OPT}" CACHE STRING "Release flags of the target image")
set(CMAKE_CXX_FLAGS_RELEASE "${AQUASERVO_TARGET_OPT}" CACHE STRING "Release flags of the target image")

# Our own reset handler and vector table (-nostartfiles); newlib-nano for
# the few libc/libgcc helpers (memcpy, soft double for configure-time
# design arithmetic). No heap: the link test proves malloc/sbrk are absent.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${AQUASERVO_CPU_FLAGS} -nostartfiles --specs=nano.specs -Wl,--gc-sections -Wl,--print-memory-usage")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
