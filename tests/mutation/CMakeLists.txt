# Mutation testing (issue 16, docs/mutation.md): the site finder, and a
# seeded sample of supervisor mutants that the supervisor's tests must all
# kill (label mutation: each mutant is a rebuild of the tests, minutes in
# all). Outside the default test preset for now: the supervision observer
# (issue 16) rewrote monitors.h after this sample's survivors were judged
# (equivalent.txt), so they must be judged again first; run it with
# `ctest --test-dir build/host -L mutation`. tests/mutation/run_mutants.sh runs any file set.
add_executable(aquaservo_mutate mutate.cc)
set(sup ${PROJECT_SOURCE_DIR}/firmware/supervisor/include/aquaservo/supervisor)
add_test(NAME test_mutation_supervisor
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_mutants.sh --build ${CMAKE_BINARY_DIR}
    --mutate $<TARGET_FILE:aquaservo_mutate> --seed 1 --count 30 --expect-killed
    --skip ${CMAKE_CURRENT_SOURCE_DIR}/equivalent.txt
    --files "firmware/supervisor/include/aquaservo/supervisor/monitors.h firmware/supervisor/include/aquaservo/supervisor/supervisor.h firmware/supervisor/include/aquaservo/supervisor/end_switch.h firmware/supervisor/include/aquaservo/supervisor/persistence.h"
    --tests "tests/unit/test_supervisor.cc tests/unit/test_supervisor_stroke.cc tests/unit/test_debounce.cc tests/unit/test_fault_hold_reset.cc")
set_tests_properties(test_mutation_supervisor PROPERTIES LABELS mutation TIMEOUT 1200)
