# Project-wide numerics and the backend-selection rule.

# Pinned numerics on every toolchain: no fused multiply-add contraction, no
# fast-math, so the step rounds identically on x86-64 SSE and Cortex-M4F VFP.
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra -Wpedantic)

# Flags for code that runs as firmware (the loop and its backends).
set(AQUASERVO_FIRMWARE_FLAGS -fno-exceptions -fno-rtti)

# aquaservo_add_executable(<name> BACKEND <backend> SOURCES <src>...)
#
# Every binary that runs the control loop names exactly one HAL backend.
# The backend is the CMake target aquaservo_hal_<backend>; linking it puts
# that backend's <aquaservo/hal/backend.h> on the include path. A missing
# or unknown backend stops the configure step.
function(aquaservo_add_executable name)
  cmake_parse_arguments(ARG "" "BACKEND" "SOURCES" ${ARGN})
  if(NOT ARG_BACKEND)
    message(FATAL_ERROR "${name}: no HAL backend given (BACKEND host_sim|qemu_mps2|stm32f4)")
  endif()
  if(NOT TARGET aquaservo_hal_${ARG_BACKEND})
    message(FATAL_ERROR "${name}: HAL backend '${ARG_BACKEND}' does not exist in this build "
                        "(no target aquaservo_hal_${ARG_BACKEND})")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE aquaservo_hal_${ARG_BACKEND})
  set_property(TARGET ${name} PROPERTY AQUASERVO_BACKEND ${ARG_BACKEND})
endfunction()
