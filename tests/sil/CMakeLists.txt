# SIL tier: the firmware loop closed around the plant simulator.
aquaservo_add_test(test_closed_loop LABELS sil SOURCES test_closed_loop.cc LIBS aquaservo_sim)
aquaservo_add_test(test_reference LABELS sil SOURCES test_reference.cc LIBS aquaservo_sim)
aquaservo_add_test(test_golden LABELS sil SOURCES test_golden.cc LIBS aquaservo_sim)
aquaservo_add_test(test_csv_roundtrip LABELS sil SOURCES test_csv_roundtrip.cc LIBS aquaservo_sim)
aquaservo_add_test(test_csv_schema LABELS sil SOURCES test_csv_schema.cc LIBS aquaservo_sim aquaservo_pil aquaservo_ident_host)
aquaservo_add_test(test_noise_loop LABELS sil SOURCES test_noise_loop.cc LIBS aquaservo_sim)
aquaservo_add_test(test_motion_sil LABELS sil SOURCES test_motion_sil.cc LIBS aquaservo_sim)
aquaservo_add_test(test_fault_campaign LABELS sil SOURCES test_fault_campaign.cc LIBS aquaservo_sim)
aquaservo_add_test(test_no_false_alarm LABELS sil SOURCES test_no_false_alarm.cc LIBS aquaservo_sim)
aquaservo_add_test(test_supervised_move LABELS sil SOURCES test_supervised_move.cc LIBS aquaservo_sim)
aquaservo_add_test(test_innovation_kalman LABELS sil SOURCES test_innovation_kalman.cc LIBS aquaservo_sim)
aquaservo_add_test(test_identification LABELS sil SOURCES test_identification.cc LIBS aquaservo_ident_host)
aquaservo_add_test(test_montecarlo LABELS sil SOURCES test_montecarlo.cc LIBS aquaservo_montecarlo)
aquaservo_add_test(test_scaled_design LABELS sil SOURCES test_scaled_design.cc LIBS aquaservo_sim)
# Every figure family the tools draw, checked on its panels (issue 17).
aquaservo_add_test(test_figures LABELS sil SOURCES test_figures.cc LIBS aquasim_commands aquabench_commands)
target_include_directories(test_figures PRIVATE ${PROJECT_SOURCE_DIR}/plant_sim/apps)
aquaservo_add_test(test_run_metrics LABELS sil SOURCES test_run_metrics.cc LIBS aquaservo_sim)
# Axes with their own stroke (1 m, 0.1 m, 0.283 m) on both plants (issue 16).
aquaservo_add_test(test_stroke_axes LABELS sil SOURCES test_stroke_axes.cc LIBS aquaservo_sim aquaservo_paramfile)
target_compile_definitions(test_stroke_axes PRIVATE AQUASERVO_CYLINDERS_DIR="${PROJECT_SOURCE_DIR}/docs/cylinders")
# Issue 20: fixed point against the double loop, golden hashes of the fixed runs.
aquaservo_add_test(test_fixed_point LABELS sil SOURCES test_fixed_point.cc LIBS aquaservo_sim)
# Issue 16: a sensor drifting 1 mm/s is stopped by the end-of-stroke switch.
aquaservo_add_test(test_end_switch_drift LABELS sil SOURCES test_end_switch_drift.cc LIBS aquaservo_sim)
# issue 18: the data-sheet family's default designs and runs
aquaservo_add_test(test_family_runs LABELS sil SOURCES test_family_runs.cc LIBS aquaservo_sim aquaservo_paramfile)
target_compile_definitions(test_family_runs PRIVATE AQUASERVO_CYLINDERS_DIR="${PROJECT_SOURCE_DIR}/docs/cylinders")
aquaservo_add_test(test_family_montecarlo LABELS sil SOURCES test_family_montecarlo.cc LIBS aquaservo_montecarlo aquaservo_sim aquaservo_paramfile)
target_compile_definitions(test_family_montecarlo PRIVATE AQUASERVO_CYLINDERS_DIR="${PROJECT_SOURCE_DIR}/docs/cylinders")
# The supervision observer: the issue-16 reproductions judged by the true position.
aquaservo_add_test(test_supervision_observer LABELS sil SOURCES test_supervision_observer.cc LIBS aquaservo_sim)
# The seeded fault sweep's sample (issue 16); aquabench faults runs 10 000.
aquaservo_add_test(test_fault_sweep LABELS sil SOURCES test_fault_sweep.cc LIBS aquaservo_sim)
# issue 19: the frequency-response reduction and model (aquasim freqresp)
aquaservo_add_test(test_freq_response LABELS sil SOURCES test_freq_response.cc LIBS aquaservo_sim)
