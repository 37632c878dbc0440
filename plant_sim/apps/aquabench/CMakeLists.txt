# aquabench: timing benchmarks (jitter, step, sim). Reuses aquasim's checked
# flag parsing and the atomic output files of aquaservo_analysis.
aquaservo_add_executable(aquabench BACKEND host_sim
  SOURCES main.cc cmd_jitter.cc cmd_step.cc cmd_sim.cc cyclictest.cc flags.cc latency_svg.cc
          report.cc cmd_target.cc ${CMAKE_CURRENT_SOURCE_DIR}/../aquasim/cli.cc)
target_link_libraries(aquabench PRIVATE aquaservo_sim aquaservo_analysis aquaservo_realtime
                      aquaservo_pil)
