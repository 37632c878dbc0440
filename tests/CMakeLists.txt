# Tests. Labels: unit (math against paper/analytic values), sil (closed-loop
# simulations and golden traces), contract (one backend contract, every
# backend), target (cross-compiled images under QEMU), timing (deterministic
# timing-record checks).

# The unit and fuzz tests as one target: what the host-asan preset builds
# (CMakePresets.json), so the sanitizer run compiles only what it runs.
add_custom_target(aquaservo_unit_tests)

# aquaservo_add_test(<name> LABELS <label>... SOURCES <src>... [LIBS <lib>...])

function(aquaservo_add_test name)
  cmake_parse_arguments(ARG "" "" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if("unit" IN_LIST ARG_LABELS OR "fuzz" IN_LIST ARG_LABELS)
    add_dependencies(aquaservo_unit_tests ${name})
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 300)
endfunction()

add_subdirectory(unit)
add_subdirectory(sil)
add_subdirectory(contract)
add_subdirectory(stm32f4_model)
# Mutation testing (issue 16).
add_subdirectory(mutation)

add_test(NAME test_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:aquasim>
  ${PROJECT_SOURCE_DIR}/docs/paper)
set_tests_properties(test_cli PROPERTIES LABELS "sil" TIMEOUT 300)
# The run summary by kind of run: a move cut short is flagged, one that settled is not.
add_test(NAME test_run_summary COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_run_summary.sh $<TARGET_FILE:aquasim>)
set_tests_properties(test_run_summary PROPERTIES LABELS "sil" TIMEOUT 120)
# The virtual axis (issue 19): the firmware application on a pty, driven by
# aquasim board; flash survives a restart and a kill -9 inside a store.
add_test(NAME test_virtual_axis COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_virtual_axis.sh $<TARGET_FILE:aquasim>)
set_tests_properties(test_virtual_axis PROPERTIES LABELS "sil" TIMEOUT 120)
# Docs as tests (issue 19): every command line of README.md and docs/*.md,
# in document order; board lines on a real-time virtual axis; the lines
# needing the QEMU/STM32 images in test_docs_images. About 45 s here.
add_test(NAME test_docs COMMAND bash ${PROJECT_SOURCE_DIR}/tests/docs/test_docs.sh ${PROJECT_SOURCE_DIR}
  ${CMAKE_BINARY_DIR})
set_tests_properties(test_docs PROPERTIES LABELS "docs" TIMEOUT 300)
# The same with the lines that need the QEMU/STM32 images (where built).
add_test(NAME test_docs_images COMMAND bash ${PROJECT_SOURCE_DIR}/tests/docs/test_docs.sh --with-images
  ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
# label open: it runs the --image virtual-axis lines (tests/target/CMakeLists.txt, "Open after this stop").
set_tests_properties(test_docs_images PROPERTIES LABELS "open" TIMEOUT 900)
# Flag tables against their own help and validation (both tools).
aquaservo_add_test(test_flag_tables LABELS unit SOURCES cli/test_flag_tables.cc
  LIBS aquasim_commands aquabench_commands)
# Black box: every flag named in a command's --help is one its parser knows.
add_test(NAME test_help COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_help.sh
  $<TARGET_FILE:aquasim> $<TARGET_FILE:aquabench>)
set_tests_properties(test_help PROPERTIES LABELS "unit" TIMEOUT 120)
# Numbers as typed: every number in help, params, summaries and JSON is the
# shortest text of its own type (issue 17).
add_executable(test_number_text cli/test_number_text.cc)
target_include_directories(test_number_text PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(test_number_text PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(test_number_text aquasim aquabench)
add_test(NAME test_number_text COMMAND test_number_text $<TARGET_FILE:aquasim> $<TARGET_FILE:aquabench>
  ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(test_number_text PROPERTIES LABELS "sil" TIMEOUT 300)
add_subdirectory(timing)
add_subdirectory(target)

# issue 18: the committed family table is what `aquasim family` prints
add_test(NAME test_family_table COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_family_table.sh $<TARGET_FILE:aquasim>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(test_family_table PROPERTIES LABELS "sil" TIMEOUT 120)

# issue 19: aquasim freqresp against the design's model (docs/technician.md)
add_test(NAME test_freqresp COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_freqresp.sh $<TARGET_FILE:aquasim>)
set_tests_properties(test_freqresp PROPERTIES LABELS "sil" TIMEOUT 60)
