# Real-time mode of the host backend: the firmware loop paced by
# CLOCK_MONOTONIC with absolute deadlines (aquabench jitter). Host-only.
find_package(Threads REQUIRED)
add_library(aquaservo_realtime STATIC src/clock.cc src/rt_setup.cc)
target_include_directories(aquaservo_realtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquaservo_realtime PUBLIC aquaservo_plant aquaservo_hal_host_sim Threads::Threads)
