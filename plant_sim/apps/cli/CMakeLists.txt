# The command-line library shared by aquasim and aquabench: flag tables that
# drive parsing, validation and --help; strict numbers; checked output files;
# the tool shell with its exit codes.
add_library(aquaservo_cli STATIC src/numbers.cc src/flag_table.cc src/output.cc src/tool.cc)
target_include_directories(aquaservo_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquaservo_cli PUBLIC aquaservo_analysis)
