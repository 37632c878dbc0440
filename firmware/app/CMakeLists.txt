# The target application: one main for every board. Built only by the
# cross presets; the board is AQUASERVO_TARGET_BACKEND (stm32f4|qemu_mps2).
add_library(aquaservo_app INTERFACE)
target_include_directories(aquaservo_app INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquaservo_app INTERFACE aquaservo_loop aquaservo_protocol aquaservo_params)

if(CMAKE_CROSSCOMPILING)
  if(NOT AQUASERVO_TARGET_BACKEND)
    message(FATAL_ERROR "cross build: set AQUASERVO_TARGET_BACKEND (stm32f4|qemu_mps2)")
  endif()
  set(image aquaservo_${AQUASERVO_TARGET_BACKEND})
  aquaservo_add_executable(${image} BACKEND ${AQUASERVO_TARGET_BACKEND} SOURCES src/main.cc)
  target_link_libraries(${image} PRIVATE aquaservo_app)
  target_compile_options(${image} PRIVATE ${AQUASERVO_FIRMWARE_FLAGS})
  set_target_properties(${image} PROPERTIES SUFFIX ".elf")
  target_link_options(${image} PRIVATE -Wl,-Map=$<TARGET_FILE_DIR:${image}>/${image}.map)
  add_custom_command(TARGET ${image} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${image}> $<TARGET_FILE_DIR:${image}>/${image}.bin
    COMMAND ${CMAKE_SIZE} -A $<TARGET_FILE:${image}>
    COMMENT "${image}: raw binary for flashing, section sizes")
  # An FPU-less board (its backend target has the property
  # AQUASERVO_TICK_NO_FLOAT, e.g. hal/qemu_microbit): the build fails, and
  # the image is deleted, when a float or soft-float routine is reachable
  # from the tick entry in the linked image's call graph
  # (toolchain/check_tick_float.py). AQUASERVO_TICK_FLOAT_CHECK=OFF skips
  # it. The qemu-m0 preset has it OFF while issue 20 is open: the
  # supervisor is still float, so 14 soft-float routines are reachable
  # from the tick; the same check runs as ctest test_m0_tick_float (label
  # `open`, outside the default test preset) and fails until it is integer.
  option(AQUASERVO_TICK_FLOAT_CHECK "check FPU-less images' tick path for float routines" ON)
  get_target_property(no_float aquaservo_hal_${AQUASERVO_TARGET_BACKEND} AQUASERVO_TICK_NO_FLOAT)
  if(no_float AND AQUASERVO_TICK_FLOAT_CHECK)
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    add_custom_command(TARGET ${image} POST_BUILD
      COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/toolchain/check_tick_float.py ${CMAKE_OBJDUMP}
              $<TARGET_FILE:${image}> aquaservo_on_tick --delete-on-failure
      COMMENT "${image}: no float or soft-float routine reachable from aquaservo_on_tick")
  endif()
endif()
