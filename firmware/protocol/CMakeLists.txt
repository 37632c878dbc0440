# The host <-> target frame format: header-only, pure, no heap. Built into
# the target images and into the host's processor-in-the-loop harness.
add_library(aquaservo_protocol INTERFACE)
target_include_directories(aquaservo_protocol INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquaservo_protocol INTERFACE aquaservo_core aquaservo_motion aquaservo_hal_facade
                      aquaservo_supervisor aquaservo_trace
                      aquaservo_ident  # ident_codec.h carries ident::IdentConfig
                      aquaservo_technician)  # technician_codec.h carries its configs
