// `aquasim run --json`: the run summary as one JSON object, keys as in
// docs/design.md ("Run summary and --json").
#pragma once

#include <string>

#include "aquaservo/plant_sim/trace.h"
#include "run_options.h"

namespace aquaservo::aquasim {

/// The run's settings and every summary figure as one JSON object (one
/// line, numbers with 17 significant digits, NaN as null).
std::string summary_json(const RunOptions& o, const plant_sim::Summary& s);

}  // namespace aquaservo::aquasim
