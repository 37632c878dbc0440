# Unit tier: the math against paper and analytic values.
aquaservo_add_test(test_design LABELS unit SOURCES test_design.cc LIBS aquaservo_analysis)
aquaservo_add_test(test_plant LABELS unit SOURCES test_plant.cc LIBS aquaservo_plant)
aquaservo_add_test(test_estimators LABELS unit SOURCES test_estimators.cc LIBS aquaservo_core)
aquaservo_add_test(test_converters LABELS unit SOURCES test_converters.cc LIBS aquaservo_plant)
aquaservo_add_test(test_no_alloc LABELS unit SOURCES test_no_alloc.cc LIBS aquaservo_plant aquaservo_hal_host_sim)
# The replaced operator delete frees what the replaced operator new took.
target_compile_options(test_no_alloc PRIVATE -Wno-mismatched-new-delete)
aquaservo_add_test(test_protocol LABELS unit SOURCES test_protocol.cc LIBS aquaservo_protocol)
aquaservo_add_test(test_firmware_app LABELS unit SOURCES test_firmware_app.cc LIBS aquaservo_app)
aquaservo_add_test(test_stm32f4_scaling LABELS unit SOURCES test_stm32f4_scaling.cc LIBS aquaservo_hal_facade)
target_include_directories(test_stm32f4_scaling PRIVATE ${PROJECT_SOURCE_DIR}/hal/stm32f4/include)
aquaservo_add_test(test_params LABELS unit SOURCES test_params.cc LIBS aquaservo_params)
aquaservo_add_test(test_design_check LABELS unit SOURCES test_design_check.cc LIBS aquaservo_analysis)
