# The STM32F4 backend on the host against the register model
# (stm32f4_model.h): the backend's own sources, compiled with the model's
# register seam (hal/stm32f4/mmio_model) instead of fixed addresses, once
# per position front end. Labels: contract (the backend contract on the
# model) and unit (the issue-21 defect tests).
set(stm32_hal ${PROJECT_SOURCE_DIR}/hal/stm32f4)
foreach(sensor analog ssi)
  add_library(aquaservo_stm32f4_model_${sensor} STATIC
    ${stm32_hal}/src/stm32f4_backend.cc ${stm32_hal}/src/stm32f4_clock.cc ${stm32_hal}/src/stm32f4_serial.cc ${stm32_hal}/src/stm32f4_valve.cc ${stm32_hal}/src/stm32f4_end_switches.cc ${stm32_hal}/position_${sensor}/src/stm32f4_position.cc
    stm32f4_model.cc stm32f4_model_regs.cc stm32f4_model_analog.cc)
  target_include_directories(aquaservo_stm32f4_model_${sensor} PUBLIC
    ${stm32_hal}/include ${stm32_hal}/position_${sensor}/include ${stm32_hal}/mmio_model/include
    ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(aquaservo_stm32f4_model_${sensor} PUBLIC aquaservo_hal_facade
    aquaservo_hal_stm32f4_front_end aquaservo_protocol)
endforeach()

aquaservo_add_test(test_contract_stm32f4_model LABELS contract SOURCES test_contract_stm32f4_model.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_loop)
aquaservo_add_test(test_contract_stm32f4_model_ssi LABELS contract SOURCES test_contract_stm32f4_model.cc
  LIBS aquaservo_stm32f4_model_ssi aquaservo_loop)
aquaservo_add_test(test_stm32f4_mask_race LABELS unit SOURCES test_stm32f4_mask_race.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_loop)
aquaservo_add_test(test_stm32f4_param_store LABELS unit SOURCES test_stm32f4_param_store.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_app)
aquaservo_add_test(test_stm32f4_watchdog LABELS unit SOURCES test_stm32f4_watchdog.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_app)
aquaservo_add_test(test_stm32f4_missed_ticks LABELS unit SOURCES test_stm32f4_missed_ticks.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_app)
aquaservo_add_test(test_stm32f4_link_ssi LABELS unit SOURCES test_stm32f4_link_ssi.cc
  LIBS aquaservo_stm32f4_model_ssi aquaservo_protocol)
aquaservo_add_test(test_stm32f4_clock LABELS unit SOURCES test_stm32f4_clock.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_app)
aquaservo_add_test(test_stm32f4_readback LABELS unit SOURCES test_stm32f4_readback.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_loop)
# The same store with the SSI image, whose frames are started by a second interrupt.
aquaservo_add_test(test_stm32f4_param_store_ssi LABELS unit SOURCES test_stm32f4_param_store.cc
  LIBS aquaservo_stm32f4_model_ssi aquaservo_app)
aquaservo_add_test(test_stm32f4_link_watchdog LABELS unit SOURCES test_stm32f4_link_watchdog.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_app)
# The DAC read back through ADC2 on PA4, both images (the SSI image's ADC is otherwise free).
aquaservo_add_test(test_stm32f4_dac_readback LABELS unit SOURCES test_stm32f4_dac_readback.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_loop)
aquaservo_add_test(test_stm32f4_dac_readback_ssi LABELS unit SOURCES test_stm32f4_dac_readback.cc
  LIBS aquaservo_stm32f4_model_ssi aquaservo_loop)
# The clock security system's NMI: valve off, watchdog reset, the history after it.
aquaservo_add_test(test_stm32f4_css LABELS unit SOURCES test_stm32f4_css.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_app)
# Issue 16: the end-of-stroke switches on PC0/PC1 trip the stroke fault.
aquaservo_add_test(test_stm32f4_end_switches LABELS unit SOURCES test_stm32f4_end_switches.cc
  LIBS aquaservo_stm32f4_model_analog aquaservo_loop)
