# Checked flag parsing and atomic output files shared by aquasim and aquabench.
add_library(aquaservo_cli STATIC src/cli.cc)
target_include_directories(aquaservo_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquaservo_cli PUBLIC aquaservo_analysis)
