// Beyond the paper: the short and long moves under the step law against
// the S-curve profile + model feedforward, for `aquasim paper` (a figure
// and a results table).
#pragma once

#include <string>
#include <vector>

#include "aquaservo/plant_sim/svg.h"
#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::aquasim {

/// The runs; index 0 = short (0.275 -> 0.28 m), 1 = long (0.25 -> 0.28 m).
struct MotionRuns {
  plant_sim::Trace step[2];      ///< the paper's law, plain step (the scenarios)
  plant_sim::Trace profiled[2];  ///< S-curve at the default limits + feedforward
  plant_sim::Trace follow[3];    ///< 0.25 -> 0.30 m profiled: Kqa x 1, x 0.8, x 1.2
  plant_sim::Trace follow_slow;  ///< Kqa x 0.8 with the velocity limit at 0.9 x 0.8 Kqa 10 V
};

/// Runs them (nominal plant, observer, default configuration).
MotionRuns run_motion_cases();

/// Panels of the figure: two columns (short, long); rows position, error
/// to the target, following error of the profile, valve command.
std::vector<plant_sim::Panel> motion_panels(const MotionRuns& m);

/// The Markdown section: settling, overshoot, saturation and peak
/// following error, step law vs profile, and the Kqa study.
std::string motion_markdown(const MotionRuns& m);

}  // namespace aquaservo::aquasim
