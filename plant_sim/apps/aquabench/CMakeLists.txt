# aquabench: timing benchmarks (jitter, step, sim, target). Uses the checked
# flag parsing of aquaservo_cli and the atomic output files of aquaservo_analysis.
aquaservo_add_executable(aquabench BACKEND host_sim
  SOURCES main.cc cmd_jitter.cc cmd_step.cc cmd_sim.cc cyclictest.cc latency_svg.cc
          report.cc cmd_target.cc cmd_alarms.cc)
target_link_libraries(aquabench PRIVATE aquaservo_cli aquaservo_sim aquaservo_analysis aquaservo_realtime
                      aquaservo_pil)
