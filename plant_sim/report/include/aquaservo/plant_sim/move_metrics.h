// Figures of merit of one stretch of a trace, from the trace alone: a move
// judged against its target, a sinusoid fitted at a known frequency, a
// reference tracked. run_metrics.h decides which stretch gets which from
// the run's own description; summarize() (trace.h) is the whole trace as
// one move.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::plant_sim {

/// The settling band of a move: 2 % of its size, never below this floor
/// (a 5 mm step's 2 % is exactly the floor; a move of a few millimetres
/// would otherwise demand sub-micrometre settling the sensor cannot show).
inline constexpr double kBandFloorM = 1.0e-4;
/// Fraction of the move's size that is the settling band.
inline constexpr double kBandFraction = 0.02;

/// A number of control periods in seconds, divided (not summed): 265
/// periods are 0.265 s, not the 0.2650000000000002 a running sum gives.
inline double periods_s(std::size_t n) {
  return static_cast<double>(n) / std::round(1.0 / core::kControlPeriodS);
}

/// Half-open row range [first, last) of a trace.
struct RowRange {
  std::size_t first = 0;
  std::size_t last = 0;
};

/// One move (a step, a profiled move, one segment of a re-targeted one)
/// judged against its target, not against the moving reference r.
struct MoveMetrics {
  double from_s = 0.0;         ///< time of the move's first row (the command)
  double to_s = 0.0;           ///< time of its last row
  double start_m = 0.0;        ///< x1 where the move starts
  double target_m = 0.0;       ///< where it is commanded to end
  double band_m = 0.0;         ///< max(kBandFraction x |target - start|, kBandFloorM)
  bool settled = false;        ///< x1 inside the band from some row to the move's last row
  double move_time_s = NAN;    ///< from from_s to the first row after which x1 stays in the band
  std::size_t settle_row = 0;  ///< that row's index (valid when settled)
  double overshoot_pct = 0.0;  ///< largest x1 beyond the target, % of |target - start|
  double final_error_m = 0.0;  ///< target - x1 at the move's last row
  double peak_following_m = 0.0;  ///< max |r - x1| (the profile the controller followed)
  double rms_following_m = 0.0;   ///< RMS of r - x1
};

/// Metrics of rows `rows` of trace as one move from start_m to target_m.
MoveMetrics move_metrics(const Trace& trace, RowRange rows, double start_m, double target_m);

/// A reference tracked after its start-up transient (sine, trajectory).
struct TrackingMetrics {
  double from_s = 0.0;      ///< first row judged (the cut)
  double to_s = 0.0;        ///< last row judged
  double rms_error_m = 0.0;   ///< RMS of r - x1
  double peak_error_m = 0.0;  ///< max |r - x1|
  std::size_t rows = 0;       ///< rows judged (0: nothing left after the cut)
};

/// r - x1 statistics over rows.
TrackingMetrics tracking_metrics(const Trace& trace, RowRange rows);

/// Least-squares fit v(t) = c + a sin(w t) + b cos(w t).
struct SineFit {
  double amplitude = 0.0;  ///< sqrt(a^2 + b^2)
  double phase_rad = 0.0;  ///< atan2(b, a): v = c + amplitude sin(w t + phase)
  double offset = 0.0;     ///< c
  bool ok = false;         ///< the normal equations were solvable
};

/// Fits x1 (position = true) or r (position = false) over rows at w_rad_s.
SineFit fit_sine(const Trace& trace, RowRange rows, double w_rad_s, bool position);

/// Rows covering whole periods of frequency f_hz after skipping the first
/// skip_periods of them from t = 0: [first row with t >= skip/f, the row
/// one whole number of periods later); empty when less than one period is
/// left in the trace.
RowRange whole_periods(const Trace& trace, double f_hz, int skip_periods);

/// Time the valve command sat at its limit: rows whose DAC code is at or
/// beyond the code either saturated command is written as (lo_code,
/// hi_code), one control period each.
double saturated_time_s(const Trace& trace, std::int32_t lo_code, std::int32_t hi_code);

}  // namespace aquaservo::plant_sim
