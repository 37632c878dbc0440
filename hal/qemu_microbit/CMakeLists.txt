# QEMU microbit board (nRF51822, Cortex-M0): processor-in-the-loop over
# UART0, parameters in the part's own flash (NVMC).
add_library(aquaservo_hal_qemu_microbit INTERFACE)
target_include_directories(aquaservo_hal_qemu_microbit INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/toolchain/startup)
target_sources(aquaservo_hal_qemu_microbit INTERFACE
  ${PROJECT_SOURCE_DIR}/toolchain/startup/reset.cc
  ${PROJECT_SOURCE_DIR}/toolchain/startup/reset_armv6m.cc
  ${PROJECT_SOURCE_DIR}/toolchain/startup/memset.cc
  ${PROJECT_SOURCE_DIR}/toolchain/startup/vectors_nrf51.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/param_pages.cc)
target_link_libraries(aquaservo_hal_qemu_microbit INTERFACE aquaservo_hal_facade aquaservo_protocol)
target_link_options(aquaservo_hal_qemu_microbit INTERFACE
  -L${PROJECT_SOURCE_DIR}/toolchain/ld -T${PROJECT_SOURCE_DIR}/toolchain/ld/nrf51822.ld)

# The sizes (hal/CMakeLists.txt: host builds and tests see them too).
target_compile_definitions(aquaservo_hal_qemu_microbit INTERFACE
  AQUASERVO_M0_TRACE_DEPTH=${AQUASERVO_M0_TRACE_DEPTH}
  AQUASERVO_M0_TIMING_SUB_BITS=${AQUASERVO_M0_TIMING_SUB_BITS})

# The Cortex-M0 has no FPU: its image build checks that the tick path
# reaches no float or soft-float routine (firmware/app/CMakeLists.txt).
set_property(TARGET aquaservo_hal_qemu_microbit PROPERTY AQUASERVO_TICK_NO_FLOAT ON)
