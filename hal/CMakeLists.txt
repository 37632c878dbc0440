# The HAL facade (what a backend must provide) and the backends. Each
# backend is a target aquaservo_hal_<name>; binaries pick one with
# aquaservo_add_executable(... BACKEND <name>).
add_library(aquaservo_hal_facade INTERFACE)
target_include_directories(aquaservo_hal_facade INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(host_sim)
else()
  add_subdirectory(stm32f4)
  add_subdirectory(qemu_mps2)
endif()
