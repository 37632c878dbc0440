// The supervisor's device state diagram as an SVG (docs/supervisor.md):
// boxes for the seven CiA 408 states with their R M H D patterns, arrows
// for the transitions with their conditions. Host-only.
#pragma once

#include <string>

namespace aquaservo::plant_sim {

/// The diagram, a complete SVG document.
std::string supervisor_state_diagram_svg();

}  // namespace aquaservo::plant_sim
