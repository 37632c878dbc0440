# STM32F407 board (RM0090 register level): timer-triggered position tick, DAC
# valve command, valve-enable GPIO, IWDG, DWT cycle counter, USART2 link.
# The position front end is AQUASERVO_STM32_POSITION_SENSOR (hal/CMakeLists.txt):
# position_analog/ or position_ssi/, each with its stm32f4_position.h and
# its Position_IRQHandler; exactly one is compiled into the image.
set(position_dir ${CMAKE_CURRENT_SOURCE_DIR}/position_${AQUASERVO_STM32_POSITION_SENSOR})
add_library(aquaservo_hal_stm32f4 INTERFACE)
# Register access: mmio_target/ (fixed RM0090 addresses) here; the host
# register-model tests (tests/stm32f4_model) compile the same sources with
# mmio_model/ instead.
target_include_directories(aquaservo_hal_stm32f4 INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/mmio_target/include
  ${position_dir}/include ${PROJECT_SOURCE_DIR}/toolchain/startup)
target_sources(aquaservo_hal_stm32f4 INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/stm32f4_backend.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/stm32f4_clock.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/stm32f4_serial.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/stm32f4_valve.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/stm32f4_end_switches.cc
  ${position_dir}/src/stm32f4_position.cc
  ${PROJECT_SOURCE_DIR}/toolchain/startup/reset.cc
  ${PROJECT_SOURCE_DIR}/toolchain/startup/reset_fpu.cc
  ${PROJECT_SOURCE_DIR}/toolchain/startup/memset.cc
  ${PROJECT_SOURCE_DIR}/toolchain/startup/vectors_stm32f407.cc)
target_link_libraries(aquaservo_hal_stm32f4 INTERFACE aquaservo_hal_facade aquaservo_hal_stm32f4_front_end
                      aquaservo_protocol)
target_link_options(aquaservo_hal_stm32f4 INTERFACE
  -L${PROJECT_SOURCE_DIR}/toolchain/ld -T${PROJECT_SOURCE_DIR}/toolchain/ld/stm32f407.ld)
