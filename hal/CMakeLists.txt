# The HAL facade (what a backend must provide) and the backends. Each
# backend is a target aquaservo_hal_<name>; binaries pick one with
# aquaservo_add_executable(... BACKEND <name>).
add_library(aquaservo_hal_facade INTERFACE)
target_include_directories(aquaservo_hal_facade INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The STM32F407 board's front ends as pure headers (scalings, SSI settings):
# the board backend, the simulator's sensor models and host unit tests
# share them. No register access; builds on every platform.
add_library(aquaservo_hal_stm32f4_front_end INTERFACE)
target_include_directories(aquaservo_hal_stm32f4_front_end INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/stm32f4/front_end/include)
target_link_libraries(aquaservo_hal_stm32f4_front_end INTERFACE aquaservo_hal_facade)

if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(host_sim)
else()
  add_subdirectory(stm32f4)
  add_subdirectory(qemu_mps2)
endif()
