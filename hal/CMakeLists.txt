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

# Which position sensor a board image reads, and its build-time settings
# (docs/target.md, "Position front ends"). Host builds see the same values,
# so the host unit tests check the image's own settings.
set(AQUASERVO_STM32_POSITION_SENSOR analog CACHE STRING "STM32F4 position front end: analog (4-20 mA) or ssi")
set_property(CACHE AQUASERVO_STM32_POSITION_SENSOR PROPERTY STRINGS analog ssi)
set(AQUASERVO_STM32_CLOCK hse CACHE STRING "STM32F4 PLL source: hse (8 MHz crystal + CSS) or hsi (internal RC)")
set_property(CACHE AQUASERVO_STM32_CLOCK PROPERTY STRINGS hse hsi)
if(NOT AQUASERVO_STM32_CLOCK MATCHES "^(hse|hsi)$")
  message(FATAL_ERROR "AQUASERVO_STM32_CLOCK must be hse or hsi, got '${AQUASERVO_STM32_CLOCK}'")
endif()
string(COMPARE EQUAL "${AQUASERVO_STM32_CLOCK}" hse aquaservo_stm32_hse)
set(AQUASERVO_STM32_OVERSAMPLING 16 CACHE STRING "analog: ADC conversions summed per tick (1, 4, 16)")
set(AQUASERVO_SSI_FRAME_BITS 25 CACHE STRING "ssi: frame bits incl. the error bit (24..26)")
set(AQUASERVO_SSI_CODE gray CACHE STRING "ssi: position code, gray or binary")
set(AQUASERVO_SSI_RESOLUTION_NM 1000 CACHE STRING "ssi: transducer resolution, nm per count (1000..5000)")
set(AQUASERVO_SSI_CLOCK_KHZ 500 CACHE STRING "ssi: SPI clock, kHz (1000, 500, 250, 125)")
if(NOT AQUASERVO_STM32_POSITION_SENSOR MATCHES "^(analog|ssi)$")
  message(FATAL_ERROR "AQUASERVO_STM32_POSITION_SENSOR must be analog or ssi, got '${AQUASERVO_STM32_POSITION_SENSOR}'")
endif()
if(NOT AQUASERVO_STM32_OVERSAMPLING MATCHES "^(1|4|16)$")
  message(FATAL_ERROR "AQUASERVO_STM32_OVERSAMPLING must be 1, 4 or 16, got '${AQUASERVO_STM32_OVERSAMPLING}'")
endif()
if(NOT AQUASERVO_SSI_CODE MATCHES "^(gray|binary)$")
  message(FATAL_ERROR "AQUASERVO_SSI_CODE must be gray or binary, got '${AQUASERVO_SSI_CODE}'")
endif()
string(COMPARE EQUAL "${AQUASERVO_SSI_CODE}" gray aquaservo_ssi_gray)
target_compile_definitions(aquaservo_hal_stm32f4_front_end INTERFACE
  AQUASERVO_STM32_CLOCK_HSE=$<BOOL:${aquaservo_stm32_hse}>
  AQUASERVO_STM32_OVERSAMPLING=${AQUASERVO_STM32_OVERSAMPLING}
  AQUASERVO_SSI_FRAME_BITS=${AQUASERVO_SSI_FRAME_BITS}
  AQUASERVO_SSI_GRAY=$<BOOL:${aquaservo_ssi_gray}>
  AQUASERVO_SSI_RESOLUTION_NM=${AQUASERVO_SSI_RESOLUTION_NM}
  AQUASERVO_SSI_CLOCK_KHZ=${AQUASERVO_SSI_CLOCK_KHZ})

# The microbit (Cortex-M0) image: what its 16 KiB of RAM leaves the loop's
# records (docs/target.md, "What 16 KiB of RAM cut"): the trace capture's
# depth (36 B a tick; 512 on the other boards) and the timing histograms'
# sub-bucket bits (four histograms in the recorder and four in the
# download snapshot, (33 - bits) * 2^bits bins of 4 B each; 5 on the other
# boards). Host builds see them too (tests/target checks the image's).
set(AQUASERVO_M0_TRACE_DEPTH 16 CACHE STRING "microbit: trace capture depth, ticks (16, 32, ... 512: a power of two)")
set(AQUASERVO_M0_TIMING_SUB_BITS 1 CACHE STRING "microbit: timing histogram sub-bucket bits (1..5; 1 since the technician functions: 16 KiB of RAM)")
if(NOT AQUASERVO_M0_TRACE_DEPTH MATCHES "^(16|32|64|128|256|512)$")
  message(FATAL_ERROR "AQUASERVO_M0_TRACE_DEPTH must be 16, 32, 64, 128, 256 or 512 (the ring's capacity is a power of two), got '${AQUASERVO_M0_TRACE_DEPTH}'")
endif()
if(NOT AQUASERVO_M0_TIMING_SUB_BITS MATCHES "^[1-5]$")
  message(FATAL_ERROR "AQUASERVO_M0_TIMING_SUB_BITS must be 1..5, got '${AQUASERVO_M0_TIMING_SUB_BITS}'")
endif()
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(host_sim)
  add_subdirectory(virtual_axis)
else()
  add_subdirectory(stm32f4)
  add_subdirectory(qemu_mps2)
  add_subdirectory(qemu_microbit)
endif()
