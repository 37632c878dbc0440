// The no-false-alarm grid of issue 16: fault-free supervised runs drawn
// over the configurations a user can reach (every estimator and both
// observer gains, Kp 300..6000 V/m, the ideal, quantised (12-16 bit),
// analog 4-20 mA and SSI sensors with noise up to 10 um, the plant spread
// wn and Kqa +-20 %, delta +-50 %, and every setpoint source: steps,
// profiled moves with a re-target, sines and recorded trajectories).
// `aquabench alarms` runs 100 000 seeds after the issue-8 sweep. Not yet
// a test: about a quarter of its runs still take a fault (docs/supervisor.md,
// "No false alarm"). Host-only.
#pragma once

#include <cstdint>
#include <functional>

#include "aquaservo/plant_sim/fault_campaign.h"

namespace aquaservo::plant_sim {

/// The fault-free run of seed.
RunSpec alarm_grid_spec(std::uint64_t seed);

/// Runs seeds [first, first + n) of the grid; progress(i) after each run
/// (may be empty). The summary counts every run that took any fault.
FalseAlarmSummary run_alarm_grid(std::uint64_t first, std::uint64_t n,
                                 const std::function<void(std::uint64_t)>& progress);

}  // namespace aquaservo::plant_sim
