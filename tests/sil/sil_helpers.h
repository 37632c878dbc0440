// Shared helpers of the closed-loop tests: run a scenario, read figures
// off a trace.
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

/// Max |r - x1| over rows with t in [from_s, to_s).
inline double max_tracking_error(const plant_sim::Trace& t, double from_s, double to_s) {
  double m = 0.0;
  for (const auto& r : t.rows)
    if (r.t_s >= from_s && r.t_s < to_s) m = std::fmax(m, std::fabs(r.r_m - r.x[0]));
  return m;
}

/// Peak-to-peak of x1 over rows with t in [from_s, to_s).
inline double peak_to_peak(const plant_sim::Trace& t, double from_s, double to_s) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& r : t.rows)
    if (r.t_s >= from_s && r.t_s < to_s) {
      lo = std::fmin(lo, r.x[0]);
      hi = std::fmax(hi, r.x[0]);
    }
  return hi - lo;
}

}  // namespace aquaservo::test
