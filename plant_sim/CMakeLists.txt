# Host side, one folder per concept, each with include/aquaservo/plant_sim/
# and src/:
#   model/    the plant the firmware is proven against
#   sensors/  converters between plant and firmware (ADC, DAC, noise)
#   faults/   fault injection (--fault) and the fault campaign
#   report/   a run's trace, its analysis, SVG figures, atomic output files
#   sil/      software in the loop: scenarios and the lockstep runner
#   setpoint/ setpoint sources: steps, profiled moves, sine, recorded trajectories
#   pil/      processor in the loop: target link, protocol session, images
#   params/   parameter files: text <-> the firmware's parameter set
#   realtime/ pacing the loop against the host clock
#   apps/     aquasim, aquabench and their shared flag parsing
add_library(aquaservo_plant STATIC sensors/src/noise.cc sensors/src/sensors.cc
            model/src/cylinder.cc model/src/nonlinear_plant.cc model/src/linearise.cc
            sensors/src/analog_transmitter.cc sensors/src/ssi_transducer.cc
            faults/src/fault_spec.cc faults/src/fault_injector.cc)
target_include_directories(aquaservo_plant PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/model/include ${CMAKE_CURRENT_SOURCE_DIR}/sensors/include
  ${CMAKE_CURRENT_SOURCE_DIR}/faults/include)
target_link_libraries(aquaservo_plant PUBLIC aquaservo_core aquaservo_hal_facade
                      aquaservo_hal_stm32f4_front_end)

add_library(aquaservo_analysis STATIC report/src/trace.cc report/src/trace_csv.cc report/src/analysis.cc
            report/src/svg.cc report/src/svg_layout.cc report/src/svg_check.cc report/src/figures.cc
            report/src/output_file.cc report/src/input_file.cc
            report/src/state_diagram.cc
            report/src/valve_activity.cc report/src/loop_margins.cc report/src/loop_check.cc report/src/move_metrics.cc)
target_include_directories(aquaservo_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/report/include)
target_link_libraries(aquaservo_analysis PUBLIC aquaservo_plant aquaservo_params)

# Parameter files: text <-> params::ParamSet, checked by the shared validation.
add_library(aquaservo_paramfile STATIC params/src/param_file.cc params/src/physical_axis.cc
            params/src/derive_plant.cc)
target_include_directories(aquaservo_paramfile PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/params/include)
target_link_libraries(aquaservo_paramfile PUBLIC aquaservo_params aquaservo_cli)

# run_metrics judges a run by its RunSpec (and the fault campaign's
# evaluation), so it is built here though it lives with the report code.
add_library(aquaservo_sim STATIC sil/src/sil_run.cc sil/src/plant_factory.cc setpoint/src/setpoint.cc
            faults/src/fault_campaign.cc report/src/run_metrics.cc report/src/run_metrics_report.cc
            faults/src/fault_sweep.cc faults/src/alarm_grid.cc)
target_include_directories(aquaservo_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sil/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/setpoint/include)
target_link_libraries(aquaservo_sim PUBLIC aquaservo_motion)
target_link_libraries(aquaservo_sim PUBLIC aquaservo_analysis aquaservo_hal_host_sim)

# Processor-in-the-loop harness: target link, protocol session, run_pil().
add_library(aquaservo_pil STATIC pil/src/pil_link.cc pil/src/pil_session.cc pil/src/pil_run.cc pil/src/pil_supervised.cc
            pil/src/pil_callgraph.cc pil/src/pil_image.cc pil/src/pil_checks.cc
            pil/src/telemetry_client.cc pil/src/pil_session_ident.cc)
target_include_directories(aquaservo_pil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/pil/include)
target_link_libraries(aquaservo_pil PUBLIC aquaservo_sim aquaservo_protocol)

add_subdirectory(apps/cli)
add_subdirectory(apps/aquasim)

add_subdirectory(realtime)
add_subdirectory(apps/aquabench)

# Plant identification: the SIL experiment and the fit of Kqa, wn, delta.
add_library(aquaservo_ident_host STATIC ident/src/identify_run.cc ident/src/identify_fit.cc
            ident/src/identify_segments.cc ident/src/identify_pil.cc)
target_include_directories(aquaservo_ident_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ident/include)
target_link_libraries(aquaservo_ident_host PUBLIC aquaservo_sim aquaservo_ident aquaservo_pil)

# Monte Carlo over nonlinear plants (aquabench montecarlo).
add_library(aquaservo_montecarlo STATIC montecarlo/src/montecarlo.cc)
target_include_directories(aquaservo_montecarlo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/montecarlo/include)
target_link_libraries(aquaservo_montecarlo PUBLIC aquaservo_sim)

# issue 18: the data-sheet family's runs and table (aquasim family, test_family_runs)
target_sources(aquaservo_sim PRIVATE report/src/family.cc)
target_link_libraries(aquaservo_sim PUBLIC aquaservo_paramfile)
# issue 18: Monte Carlo over the data-sheet family (aquabench family-mc)
target_sources(aquaservo_montecarlo PRIVATE montecarlo/src/family_montecarlo.cc)
# issue 19: the frequency-response reduction and model (aquasim freqresp)
target_sources(aquaservo_analysis PRIVATE report/src/freq_response.cc)
