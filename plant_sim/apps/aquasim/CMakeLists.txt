aquaservo_add_executable(aquasim BACKEND host_sim
  SOURCES main.cc cmd_design.cc cmd_params.cc design_flags.cc cmd_run.cc cmd_paper.cc run_options.cc paper_table.cc)
target_link_libraries(aquasim PRIVATE aquaservo_cli aquaservo_sim aquaservo_analysis aquaservo_pil aquaservo_paramfile)
