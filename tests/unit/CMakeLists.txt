# Unit tier: the math against paper and analytic values.
aquaservo_add_test(test_design LABELS unit SOURCES test_design.cc LIBS aquaservo_analysis)
aquaservo_add_test(test_plant LABELS unit SOURCES test_plant.cc LIBS aquaservo_plant)
aquaservo_add_test(test_estimators LABELS unit SOURCES test_estimators.cc LIBS aquaservo_core)
aquaservo_add_test(test_kalman LABELS unit SOURCES test_kalman.cc LIBS aquaservo_analysis)
aquaservo_add_test(test_converters LABELS unit SOURCES test_converters.cc LIBS aquaservo_plant)
aquaservo_add_test(test_no_alloc LABELS unit SOURCES test_no_alloc.cc LIBS aquaservo_plant aquaservo_hal_host_sim)
# The replaced operator delete frees what the replaced operator new took.
target_compile_options(test_no_alloc PRIVATE -Wno-mismatched-new-delete)
aquaservo_add_test(test_protocol LABELS unit SOURCES test_protocol.cc LIBS aquaservo_protocol)
aquaservo_add_test(test_firmware_app LABELS unit SOURCES test_firmware_app.cc LIBS aquaservo_app)
aquaservo_add_test(test_plant_side LABELS unit SOURCES test_plant_side.cc LIBS aquaservo_app)
aquaservo_add_test(test_ident_service LABELS unit SOURCES test_ident_service.cc LIBS aquaservo_app)
aquaservo_add_test(test_stm32f4_scaling LABELS unit SOURCES test_stm32f4_scaling.cc LIBS aquaservo_hal_stm32f4_front_end)
aquaservo_add_test(test_position_sensors LABELS unit SOURCES test_position_sensors.cc LIBS aquaservo_plant aquaservo_hal_host_sim)
aquaservo_add_test(test_stm32f4_front_end LABELS unit SOURCES test_stm32f4_front_end.cc LIBS aquaservo_plant)
aquaservo_add_test(test_motion LABELS unit SOURCES test_motion.cc LIBS aquaservo_motion)
aquaservo_add_test(test_params LABELS unit SOURCES test_params.cc LIBS aquaservo_params)
aquaservo_add_test(test_design_check LABELS unit SOURCES test_design_check.cc LIBS aquaservo_analysis)
aquaservo_add_test(test_loop_check LABELS unit SOURCES test_loop_check.cc LIBS aquaservo_analysis aquaservo_plant)
aquaservo_add_test(test_param_file LABELS unit SOURCES test_param_file.cc LIBS aquaservo_paramfile)
aquaservo_add_test(test_physical_axis LABELS unit SOURCES test_physical_axis.cc LIBS aquaservo_paramfile)
target_compile_definitions(test_physical_axis PRIVATE
  AQUASERVO_CYLINDERS_DIR="${PROJECT_SOURCE_DIR}/docs/cylinders")
aquaservo_add_test(test_param_storage LABELS unit SOURCES test_param_storage.cc LIBS aquaservo_params)
aquaservo_add_test(test_supervisor LABELS unit SOURCES test_supervisor.cc LIBS aquaservo_supervisor)
aquaservo_add_test(test_supervisor_stroke LABELS unit SOURCES test_supervisor_stroke.cc LIBS aquaservo_params aquaservo_loop)
aquaservo_add_test(test_fault_code_names LABELS unit SOURCES test_fault_code_names.cc LIBS aquaservo_sim)
aquaservo_add_test(test_nonlinear_plant LABELS unit SOURCES test_nonlinear_plant.cc LIBS aquaservo_plant)
aquaservo_add_test(test_ident_experiment LABELS unit SOURCES test_ident_experiment.cc LIBS aquaservo_ident aquaservo_analysis)
aquaservo_add_test(test_stability LABELS unit SOURCES test_stability.cc LIBS aquaservo_plant)
# Fuzz: >= 1e6 random and mutated frames through the application (label fuzz).
aquaservo_add_test(test_fuzz_frames LABELS fuzz SOURCES test_fuzz_frames.cc LIBS aquaservo_app)
aquaservo_add_test(test_trace_capture LABELS unit SOURCES test_trace_capture.cc LIBS aquaservo_app)
# Issue 20: the fixed-point scalar against exact 128-bit arithmetic.
aquaservo_add_test(test_fixed LABELS unit SOURCES test_fixed.cc LIBS aquaservo_core)
# Issue 20: the fixed-point step at the edge of every derived range.
aquaservo_add_test(test_fixed_range LABELS unit SOURCES test_fixed_range.cc LIBS aquaservo_loop)
# Issue 20: the motion generator in fixed point against double.
aquaservo_add_test(test_motion_fixed LABELS unit SOURCES test_motion_fixed.cc LIBS aquaservo_loop)
# The virtual axis's flash file under the A/B storage, killed after every operation (issue 19).
aquaservo_add_test(test_file_param_flash LABELS unit SOURCES test_file_param_flash.cc
  LIBS aquaservo_params aquaservo_hal_virtual_axis)
# Issue 16: fresh frames only (sequence numbers) and the state rules of 0x30 and 0x03.
aquaservo_add_test(test_frame_sequence LABELS unit SOURCES test_frame_sequence.cc LIBS aquaservo_app)
# Technician functions (issue 19) on the application with a plant behind it (plant_rig.h).
aquaservo_add_test(test_valve_test LABELS unit SOURCES test_valve_test.cc LIBS aquaservo_app aquaservo_plant)
aquaservo_add_test(test_null_offset LABELS unit SOURCES test_null_offset.cc LIBS aquaservo_app aquaservo_plant)
aquaservo_add_test(test_jog LABELS unit SOURCES test_jog.cc LIBS aquaservo_app aquaservo_plant)
# FAULT_HOLD stays supervised; the supervision observer's residual (issue 16).
aquaservo_add_test(test_supervisor_hold LABELS unit SOURCES test_supervisor_hold.cc LIBS aquaservo_supervisor)
# Issue 16: the debounce's arithmetic, by hand (kills a mutation survivor, docs/mutation.md).
aquaservo_add_test(test_debounce LABELS unit SOURCES test_debounce.cc LIBS aquaservo_supervisor)
# Issue 16: the reset out of FAULT_HOLD (kills a mutation survivor, docs/mutation.md).
aquaservo_add_test(test_fault_hold_reset LABELS unit SOURCES test_fault_hold_reset.cc LIBS aquaservo_supervisor)
# Issue 16: the control law term by term on a moving axis (kills controller.h mutation survivors).
aquaservo_add_test(test_control_law LABELS unit SOURCES test_control_law.cc LIBS aquaservo_core)
