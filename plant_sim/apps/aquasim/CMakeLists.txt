# aquasim: commands in a library (their flag tables are tested directly,
# tests/cli/test_flag_tables.cc), main.cc is only the tool shell.
add_library(aquasim_commands STATIC cmd_design.cc design_report.cc cmd_params.cc design_flags.cc cmd_run.cc cmd_paper.cc paper_figures.cc cmd_plot.cc
            paper_motion.cc run_options.cc run_figure.cc setpoint_flags.cc paper_table.cc sensor_options.cc noise_study.cc
            cmd_identify.cc cmd_faults.cc fault_figure.cc cmd_board.cc board_ident.cc board_telemetry.cc run_settings_json.cc
            board_params.cc target_flags.cc
            fixed_report.cc cmd_virtual_axis.cc cmd_virtual_axis_image.cc virtual_axis_shell.cc)
# Technician functions (issue 19, docs/technician.md).
target_sources(aquasim_commands PRIVATE board_technician.cc board_jog.cc)
target_include_directories(aquasim_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(aquasim_commands PUBLIC aquaservo_cli aquaservo_sim aquaservo_analysis aquaservo_pil aquaservo_ident_host
                      aquaservo_paramfile
                      aquaservo_hal_host_sim
                      aquaservo_hal_virtual_axis aquaservo_realtime)
aquaservo_add_executable(aquasim BACKEND host_sim SOURCES main.cc)
target_link_libraries(aquasim PRIVATE aquasim_commands)
# issue 18: aquasim family
target_sources(aquasim_commands PRIVATE cmd_family.cc)
# issue 19: aquasim freqresp (docs/technician.md, "Frequency response")
target_sources(aquasim_commands PRIVATE cmd_freqresp.cc)
