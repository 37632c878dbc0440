# The virtual axis's board (`aquasim virtual-axis`): the target application
# bound to the plant simulator and a pseudo-terminal, with its parameter
# flash in a file. Host only; header-only like host_sim.
add_library(aquaservo_hal_virtual_axis INTERFACE)
target_include_directories(aquaservo_hal_virtual_axis INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquaservo_hal_virtual_axis INTERFACE aquaservo_hal_host_sim aquaservo_app)
