// Turns traces and loci into plot panels (the paper's figure layouts).
#pragma once

#include <string>
#include <vector>

#include "aquaservo/plant_sim/analysis.h"
#include "aquaservo/plant_sim/svg.h"
#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::plant_sim {

/// Position with setpoint, tracking error r - x1, valve command (Figs. 3-4).
std::vector<Panel> response_panels(const Trace& t);

/// True states against the estimates the controller used (Figs. 5-8, 12, ...).
std::vector<Panel> state_panels(const Trace& t, const std::string& estimate_label);

/// Estimation errors x - xh for each state (Figs. 10-11, 15-16, 20-21).
std::vector<Panel> estimation_error_panels(const Trace& t);

/// Tracking error r - x1 of the short and long runs in one panel each
/// (Figs. 6b, 9, 14, 19).
std::vector<Panel> tracking_error_panels(const Trace& short_run, const Trace& long_run);

/// Root locus: every pole of every gain as a point in the s-plane.
Panel locus_panel(const std::string& title, const std::vector<LocusPoint>& locus);

}  // namespace aquaservo::plant_sim
