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
endif()
