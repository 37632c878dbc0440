# Project-wide numerics and the backend-selection rule.

# Pinned numerics on every toolchain: no fused multiply-add contraction, no
# fast-math, so the step rounds identically on x86-64 SSE and Cortex-M4F VFP.
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra -Wpedantic)

# Warnings are errors in the project's own code (every target is defined
# in this project; the toolchain's and the standard library's headers are
# system headers, which GCC does not warn about). Off for a compiler the
# project was not checked with: -DAQUASERVO_WERROR=OFF.
option(AQUASERVO_WERROR "treat compiler warnings as errors" ON)
if(AQUASERVO_WERROR)
  add_compile_options(-Werror)
endif()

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

# Test binaries are not part of `all`: the README's main command (`cmake
# --build --preset host`) builds the firmware libraries and the tools only.
# Target aquaservo_tests (build preset host-tests, used by tests/run_all.sh)
# builds every test binary. Every target defined under dir (recursively) is
# moved there, so a test added with add_executable or aquaservo_add_test
# anywhere under tests/ follows without further edits.
function(aquaservo_tests_outside_all dir)
  if(NOT TARGET aquaservo_tests)
    add_custom_target(aquaservo_tests)
  endif()
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(NOT type STREQUAL "INTERFACE_LIBRARY" AND NOT t STREQUAL "aquaservo_tests")
      set_target_properties(${t} PROPERTIES EXCLUDE_FROM_ALL ON)
      add_dependencies(aquaservo_tests ${t})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    aquaservo_tests_outside_all(${sub})
  endforeach()
endfunction()
