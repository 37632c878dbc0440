# Timing records and the real-time mode: deterministic checks only (fed
# values, injected clocks, JSON keys) plus a 1 s smoke run with sanity
# bounds. Performance figures live in aquabench, not here.
aquaservo_add_test(test_histogram LABELS timing SOURCES test_histogram.cc LIBS aquaservo_timing)
aquaservo_add_test(test_snapshot_concurrent LABELS timing
  SOURCES test_snapshot_concurrent.cc LIBS aquaservo_timing aquaservo_realtime)
aquaservo_add_test(test_paced_loop LABELS timing
  SOURCES test_paced_loop.cc LIBS aquaservo_realtime aquaservo_sim)

foreach(t test_aquabench_cli test_jitter_smoke)
  aquaservo_add_test(${t} LABELS timing SOURCES ${t}.cc)
  target_compile_definitions(${t} PRIVATE AQUABENCH_PATH="$<TARGET_FILE:aquabench>")
  add_dependencies(${t} aquabench)
endforeach()
