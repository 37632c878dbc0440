# Host side: plant model, converters, SIL runner, analysis, plots, aquasim.
add_library(aquaservo_plant STATIC src/noise.cc src/sensors.cc)
target_include_directories(aquaservo_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquaservo_plant PUBLIC aquaservo_core aquaservo_hal_facade)

add_library(aquaservo_sim STATIC src/trace.cc src/sil_run.cc)
target_link_libraries(aquaservo_sim PUBLIC aquaservo_plant aquaservo_hal_host_sim)

add_library(aquaservo_analysis STATIC src/analysis.cc src/svg.cc src/figures.cc src/output_file.cc)
target_link_libraries(aquaservo_analysis PUBLIC aquaservo_plant)

# Processor-in-the-loop harness: target link, protocol session, run_pil().
add_library(aquaservo_pil STATIC src/pil_link.cc src/pil_session.cc src/pil_run.cc
            src/pil_callgraph.cc src/pil_image.cc)
target_link_libraries(aquaservo_pil PUBLIC aquaservo_sim aquaservo_protocol)

add_subdirectory(apps/cli)
add_subdirectory(apps/aquasim)

add_subdirectory(realtime)
add_subdirectory(apps/aquabench)
