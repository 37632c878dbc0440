// Fitting Kqa, wn and delta of G(s) = Kqa wn^2 / (s (s^2 + 2 delta wn s +
// wn^2)) to a trace: measured position y and applied valve voltage u, one
// row per 1 ms tick. Method (docs/identification.md): an output-error fit
// of the exact zero-order-hold discretisation of G driven by the recorded
// u, on the record split into sliding segments.
//
// Sliding segments: Coulomb friction is a constant force while the piston
// slides one way and switches at every velocity reversal, which a linear
// model cannot follow. The record is cut where the velocity (estimated
// from y) changes sign; the first guard_ticks after each cut (the
// reversal itself) are not fitted, and each remaining segment gets its own
// free initial state and its own valve offset, so the constant friction
// force of the segment (and the flow it costs through the valve and the
// leakage) never biases the shared Kqa, wn, delta. Segments moving out and
// in get their own flow gain (a single-rod cylinder's valve gain differs
// by direction); Kqa is their mean, as the mid-stroke linearisation's.
// A record without long one-way stretches (a step response, a PRBS with
// no bias) is fitted as one segment.
//
// For a given (wn, delta) the output is linear in every other parameter
// (gains, initial states, offsets): they are solved by linear least
// squares (variable projection), and (wn, delta) found by a log grid
// over the accepted ranges then Levenberg-Marquardt.
// Closed loop: u is known exactly, the model is strictly proper, and the
// noise is on the measurement only, so the output error at the true
// parameters is the sensor noise, uncorrelated with the past inputs that
// predict it: the fit is consistent although u depends on past y.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "aquaservo/core/model.h"

namespace aquaservo::plant_sim {

/// How the record is cut into sliding segments.
struct SegmentRule {
  int velocity_window_ticks = 10;  ///< velocity estimate: (y[k+w] - y[k-w]) / (2 w Ts)
  int guard_ticks = 30;            ///< not fitted after each cut (the reversal), ticks
  int min_ticks = 100;             ///< shorter stretches are not fitted, ticks
  double min_kept_fraction = 0.5;  ///< below this the whole record is one segment
  double min_opening_spread_v = 0.2;  ///< segments' mean |u| spread needed to fit kappa, volts
};

/// One fitted stretch of the record: samples [begin, end), moving one way.
struct FitSegment {
  std::size_t begin = 0;
  std::size_t end = 0;
  int direction = 0;  ///< +1 extending, -1 retracting, 0 the whole record
};

/// The sliding segments of y (m), ts_s apart, under rule (public for tests).
std::vector<FitSegment> sliding_segments(const std::vector<double>& y_m, double ts_s,
                                         const SegmentRule& rule = {});

/// Outcome of identify().
struct IdentFit {
  core::PlantParams plant{};     ///< the fitted Kqa (mean of the directions), wn, delta
  core::PlantParams std_dev{};   ///< 1-sigma standard errors (same units)
  core::PlantParams start{};     ///< the grid start (Kqa: its least-squares value)
  double kqa_extend = 0.0;       ///< flow gain of the extending segments, m/(s V) (0: none)
  double kqa_retract = 0.0;      ///< flow gain of the retracting segments, m/(s V) (0: none)
  double kappa_per_v = 0.0;      ///< damping added per volt of mean valve opening (0: not fitted)
  double offset_v = 0.0;         ///< valve null offset, volts (mean over the segments)
  double friction_offset_v = 0.0;  ///< half the out/in offset difference: friction as volts
  double x0_m = 0.0;             ///< fitted initial position of the first segment
  double rms_residual_m = 0.0;   ///< RMS of y - y_model over the fitted samples
  std::size_t segments = 0;      ///< sliding segments fitted (1: the whole record)
  std::size_t samples_fitted = 0;  ///< samples in the cost
  int iterations = 0;            ///< Levenberg-Marquardt iterations
  bool ok = false;
  std::string error;             ///< why not ok
};

/// Largest accepted 1-sigma standard error of Kqa, wn or delta, as a
/// fraction of the value. Fits of real experiments stay below 1.5 %
/// (docs/identification.md, the nonlinear plant's delta); a record of
/// noise gives hundreds of percent.
inline constexpr double kMaxRelativeStdDev = 0.10;

/// Fits y (m) against u (V), samples ts_s apart (u_k held over [k, k+1)).
/// Needs at least 100 samples and an input that excites the plant; a fit
/// whose parameters are undetermined (relative 1-sigma above
/// kMaxRelativeStdDev) is not ok, with the reason in error.
IdentFit identify(const std::vector<double>& y_m, const std::vector<double>& u_v, double ts_s,
                  const SegmentRule& rule = {});

}  // namespace aquaservo::plant_sim
