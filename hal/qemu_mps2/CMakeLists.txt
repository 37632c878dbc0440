# QEMU mps2-an386 board (Cortex-M4F): processor-in-the-loop over UART0.
add_library(aquaservo_hal_qemu_mps2 INTERFACE)
target_include_directories(aquaservo_hal_qemu_mps2 INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/toolchain/startup)
target_sources(aquaservo_hal_qemu_mps2 INTERFACE
  ${PROJECT_SOURCE_DIR}/toolchain/startup/reset.cc
  ${PROJECT_SOURCE_DIR}/toolchain/startup/reset_fpu.cc
  ${PROJECT_SOURCE_DIR}/toolchain/startup/memset.cc
  ${PROJECT_SOURCE_DIR}/toolchain/startup/vectors_mps2_an386.cc)
target_link_libraries(aquaservo_hal_qemu_mps2 INTERFACE aquaservo_hal_facade aquaservo_protocol)
target_link_options(aquaservo_hal_qemu_mps2 INTERFACE
  -L${PROJECT_SOURCE_DIR}/toolchain/ld -T${PROJECT_SOURCE_DIR}/toolchain/ld/mps2_an386.ld)
