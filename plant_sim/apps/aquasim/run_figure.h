// The figure of `aquasim run --svg`: position, error, valve command and
// the three states with their estimates, titled from the run's own setpoint
// source and settings; tests/sil/test_figures.cc checks it.
#pragma once

#include "aquaservo/plant_sim/svg.h"
#include "aquaservo/plant_sim/trace.h"
#include "run_options.h"

namespace aquaservo::aquasim {

/// The run's title: what the setpoint did ("Short trajectory 0.275 -> 0.28 m",
/// "Sine 10 mm, 1 Hz around 0.25 m", ...) over run_settings(o).
std::string run_figure_title(const RunOptions& o);

/// The figure of one run (o as parsed, trace as run).
plant_sim::Figure run_figure(const RunOptions& o, const plant_sim::Trace& trace);

}  // namespace aquaservo::aquasim
