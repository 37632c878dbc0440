// Shared helper of the closed-loop tests: run a scenario.
#pragma once

#include <cmath>

#include "aquaservo/plant_sim/sil_run.h"

namespace aquaservo::test {

/// Runs one SIL scenario with the default configuration except for the
/// fields the caller changes.
template <class Change>
plant_sim::Trace run_case(plant_sim::Scenario s, Change change) {
  plant_sim::RunSpec spec;
  spec.scenario = s;
  change(spec);
  return plant_sim::run_sil(spec);
}

using plant_sim::max_tracking_error;
using plant_sim::peak_to_peak;

}  // namespace aquaservo::test
