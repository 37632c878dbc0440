# Target-independent firmware: header-only, compiled into each binary with
# that binary's toolchain flags.
add_library(aquaservo_core INTERFACE)
target_include_directories(aquaservo_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_compile_features(aquaservo_core INTERFACE cxx_std_20)

add_library(aquaservo_loop INTERFACE)
target_include_directories(aquaservo_loop INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/loop/include)
target_link_libraries(aquaservo_loop INTERFACE aquaservo_core aquaservo_hal_facade)

# Timing records of the loop (latency, period, compute histograms):
# header-only, no heap, the same code on host and target.
add_library(aquaservo_timing INTERFACE)
target_include_directories(aquaservo_timing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/timing/include)
target_compile_features(aquaservo_timing INTERFACE cxx_std_20)
target_link_libraries(aquaservo_loop INTERFACE aquaservo_timing aquaservo_supervisor)

# Motion profiles: jerk-limited trajectory generator (pure, header-only).
add_library(aquaservo_motion INTERFACE)
target_include_directories(aquaservo_motion INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/motion/include)
target_link_libraries(aquaservo_motion INTERFACE aquaservo_core)
target_link_libraries(aquaservo_loop INTERFACE aquaservo_motion)

# Trace capture ring (issue 8 telemetry): pure, header-only, no heap.
add_library(aquaservo_trace INTERFACE)
target_include_directories(aquaservo_trace INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/trace/include)
target_compile_features(aquaservo_trace INTERFACE cxx_std_20)

# Technician functions (issue 19): valve test, fault context. Pure,
# header-only, no heap, no libm; the loop runs the valve test in place of
# the controller (set_valve_test).
add_library(aquaservo_technician INTERFACE)
target_include_directories(aquaservo_technician INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/technician/include)
target_compile_features(aquaservo_technician INTERFACE cxx_std_20)
target_link_libraries(aquaservo_loop INTERFACE aquaservo_technician)

# Host <-> target link frames (processor in the loop, board link).
add_subdirectory(protocol)

# Device state machine and monitors (issue 8): pure, header-only.
add_library(aquaservo_supervisor INTERFACE)
target_include_directories(aquaservo_supervisor INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/supervisor/include)
target_compile_features(aquaservo_supervisor INTERFACE cxx_std_20)
# One axis's parameter set: field table, validation, design checks, flash
# record and storage. Header-only, no heap, the same code on host and target.
add_library(aquaservo_params INTERFACE)
target_include_directories(aquaservo_params INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/params/include)
target_link_libraries(aquaservo_params INTERFACE aquaservo_core aquaservo_loop)
target_link_libraries(aquaservo_supervisor INTERFACE aquaservo_core)

# Plant identification on the target: PRBS excitation and the low-gain
# experiment. Header-only, no heap, no libm, integer ticks.
add_library(aquaservo_ident INTERFACE)
target_include_directories(aquaservo_ident INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/ident/include)
target_link_libraries(aquaservo_ident INTERFACE aquaservo_params)
# The loop runs the experiment in place of the controller (set_experiment).
target_link_libraries(aquaservo_loop INTERFACE aquaservo_ident)
