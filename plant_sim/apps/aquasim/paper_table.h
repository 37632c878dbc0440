// The simulations behind `aquasim paper` and the results table that sets
// the computed numbers beside the paper's.
#pragma once

#include <string>

#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::aquasim {

/// Every run the paper's figures need; index 0 = short, 1 = long.
struct PaperRuns {
  plant_sim::Trace full[2];        ///< section 4: measured states
  plant_sim::Trace observer[2];    ///< section 5: observer
  plant_sim::Trace observer_x0[2]; ///< observer started at 0.26 m
  plant_sim::Trace wn[2];          ///< plant wn +20 %
  plant_sim::Trace kqa[2];         ///< plant Kqa +20 %
  plant_sim::Trace filter30[2];    ///< section 6, p_f = 30 rad/s
  plant_sim::Trace filter100[2];   ///< section 6, p_f = 100 rad/s
};

/// Duration of the section-6 runs: long enough to tell convergence from a
/// slowly growing oscillation; the same 3 s and the same windows
/// (kEarlyWindow, kLateWindow) as tests/sil/test_closed_loop.cc, so the
/// table and the test bound quoted in docs/results.md agree.
inline constexpr long kFilterRunTicks = 3000;
inline constexpr double kEarlyWindow[2] = {1.0, 1.5};  ///< s
inline constexpr double kLateWindow[2] = {2.5, 3.0};   ///< s

/// Runs all cases with the default configuration (Kp = 2500 V/m, paper K).
PaperRuns run_paper_cases();

/// The Markdown results table (computed vs paper).
std::string results_markdown(const PaperRuns& runs);

}  // namespace aquaservo::aquasim
