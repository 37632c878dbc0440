# Lockstep simulator backend (software in the loop).
add_library(aquaservo_hal_host_sim INTERFACE)
target_include_directories(aquaservo_hal_host_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquaservo_hal_host_sim INTERFACE aquaservo_hal_facade aquaservo_plant aquaservo_loop)
