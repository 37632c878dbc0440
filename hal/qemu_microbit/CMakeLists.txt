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

# What the 16 KiB of RAM leaves the loop's records (docs/target.md,
# "Cortex-M0"): the trace capture's depth (36 B a tick; 512 on the other
# boards) and the timing histograms' sub-bucket bits (four histograms in
# the recorder and four in the download snapshot, (33 - bits) * 2^bits
# bins of 4 B each; 5 on the other boards).
set(AQUASERVO_M0_TRACE_DEPTH 32 CACHE STRING "microbit: trace capture depth, ticks (16..512)")
set(AQUASERVO_M0_TIMING_SUB_BITS 2 CACHE STRING "microbit: timing histogram sub-bucket bits (1..5)")
if(NOT AQUASERVO_M0_TRACE_DEPTH MATCHES "^[0-9]+$" OR AQUASERVO_M0_TRACE_DEPTH LESS 16
   OR AQUASERVO_M0_TRACE_DEPTH GREATER 512)
  message(FATAL_ERROR "AQUASERVO_M0_TRACE_DEPTH must be 16..512, got '${AQUASERVO_M0_TRACE_DEPTH}'")
endif()
if(NOT AQUASERVO_M0_TIMING_SUB_BITS MATCHES "^[1-5]$")
  message(FATAL_ERROR "AQUASERVO_M0_TIMING_SUB_BITS must be 1..5, got '${AQUASERVO_M0_TIMING_SUB_BITS}'")
endif()
target_compile_definitions(aquaservo_hal_qemu_microbit INTERFACE
  AQUASERVO_M0_TRACE_DEPTH=${AQUASERVO_M0_TRACE_DEPTH}
  AQUASERVO_M0_TIMING_SUB_BITS=${AQUASERVO_M0_TIMING_SUB_BITS})

# The Cortex-M0 has no FPU: its image build checks that the tick path
# reaches no float or soft-float routine (firmware/app/CMakeLists.txt).
set_property(TARGET aquaservo_hal_qemu_microbit PROPERTY AQUASERVO_TICK_NO_FLOAT ON)
