# aquabench: timing benchmarks (jitter, step, sim, target). Commands in a
# library (their flag tables are tested directly, tests/cli/test_flag_tables.cc);
# main.cc is only the tool shell.
add_library(aquabench_commands STATIC cmd_jitter.cc cmd_step.cc cmd_sim.cc cyclictest.cc latency_svg.cc
            report.cc cmd_target.cc target_census.cc cmd_alarms.cc cmd_montecarlo.cc
            cmd_faults.cc)
target_include_directories(aquabench_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(aquabench_commands PUBLIC aquaservo_cli aquaservo_sim aquaservo_analysis aquaservo_montecarlo
                      aquaservo_realtime aquaservo_pil aquaservo_hal_host_sim)
aquaservo_add_executable(aquabench BACKEND host_sim SOURCES main.cc)
target_link_libraries(aquabench PRIVATE aquabench_commands)
# issue 18: aquabench family-mc
target_sources(aquabench_commands PRIVATE cmd_family_mc.cc)
