// The truthful judgement of one run: its kind (a step or move, a tracked
// sine or trajectory, an injected fault) taken from the run's own
// description (RunSpec), every figure computed from the trace against
// what the run was asked to do (the final target, each segment's target,
// the sine's frequency), never against the moving reference or a frozen
// measurement. `aquasim run` prints and writes these (docs/design.md, "Run
// summary, valve activity and --json").
#pragma once

#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/move_metrics.h"
#include "aquaservo/plant_sim/scenario.h"
#include "aquaservo/plant_sim/trace.h"
#include "aquaservo/plant_sim/valve_activity.h"

namespace aquaservo::plant_sim {

/// What a run is judged as.
enum class RunKind : std::uint8_t {
  kMove,      ///< a step or profiled move, possibly re-targeted (segments)
  kTracking,  ///< a streamed sine or trajectory
  kFault,     ///< a supervised run with an injected fault
};

/// The start-up a streamed reference is judged after: ten time constants
/// of the regulator's slowest (-100 rad/s) pole. A trajectory is judged
/// from this long after its first row's time.
inline constexpr double kStartupS = 0.1;
/// Periods of a sine skipped before it is judged, at least: the first full
/// period holds the start-up (the step from rest onto a moving reference
/// and the observer's first correction); a sine faster than 10 Hz skips
/// the whole periods that cover kStartupS.
inline constexpr int kSineSkipPeriods = 1;

/// Whole periods of a sine of f_hz skipped: max(kSineSkipPeriods, ceil(kStartupS f)).
inline int sine_skip_periods(double f_hz) {
  const int cover = static_cast<int>(std::ceil(kStartupS * f_hz - 1e-9));
  return cover > kSineSkipPeriods ? cover : kSineSkipPeriods;
}

/// Sine response at the sine's own frequency (kTracking, sine only).
struct SineResponse {
  bool valid = false;            ///< at least one whole period after the cut
  double freq_hz = 0.0;          ///< the sine's frequency
  double periods = 0.0;          ///< whole periods fitted
  double skipped_periods = 0.0;  ///< whole periods cut before them (sine_skip_periods())
  double amplitude_ratio = NAN;  ///< fitted x1 amplitude / fitted r amplitude
  double phase_lag_deg = NAN;    ///< phase(r) - phase(x1), degrees in (-180, 180]
};

/// Outcome of an injected fault (kFault).
struct FaultMetrics {
  std::string fault;                ///< the first injection's kind name
  double inject_s = 0.0;            ///< its injection time
  bool detected = false;            ///< a fault was taken at or after the injection
  double detect_s = NAN;            ///< time of the first fault taken since
  double latency_s = NAN;           ///< detect_s - inject_s
  std::uint8_t fault_code = 0;      ///< supervisor::FaultCode taken
  bool reaction_hold = false;       ///< the monitor's reaction: HOLD (else DISABLE)
  std::uint8_t final_state = 0;     ///< supervisor::DeviceState at the end
  double rest_position_m = 0.0;     ///< x1 of the last row
  bool at_rest = false;             ///< |x2| < kRestSpeedMps over the last kRestRows rows
  double rest_error_m = 0.0;        ///< target - rest_position_m
  double travel_after_detection_m = NAN;  ///< max |x1 - x1(detection)| from the detection on
};

/// |x2| below which the axis counts as at rest, m/s (a micrometre per millisecond).
inline constexpr double kRestSpeedMps = 1.0e-3;
/// Rows at the end of a run over which at_rest is judged (20 ms).
inline constexpr std::size_t kRestRows = 20;

/// Every figure of one run.
struct RunMetrics {
  RunKind kind = RunKind::kMove;
  double target_m = 0.0;       ///< the final target as the firmware got it (a float; a sine: its centre)
  double final_error_m = 0.0;  ///< target_m - x1 of the last row
  /// kMove: one per commanded target, in order; kFault: the moves before
  /// the injection (the last one cut at the injection).
  std::vector<MoveMetrics> moves;
  bool settled = false;        ///< kMove: the last move settled by the run's end
  bool profiled = false;       ///< the reference is a profile (S-curve move): following error applies
  TrackingMetrics tracking{};  ///< kTracking: r - x1 after the cut
  SineResponse sine{};         ///< kTracking, sine
  FaultMetrics fault{};        ///< kFault
  double valve_limit_v = 0.0;  ///< |u| the controller saturates at, before the direction scale
  double saturation_time_s = 0.0;  ///< rows whose DAC code is the saturated command's (either direction)
  double est_from_s = NAN;     ///< first row the estimator ran (NaN: never)
  double max_position_est_error_m = 0.0;   ///< max |x1 - xh1| over the rows the estimator ran
  double max_velocity_est_error_mps = 0.0; ///< max |x2 - xh2| over them
  double iae_velocity_est_m = 0.0;         ///< sum |x2 - xh2| dt over them
  bool activity_valid = false;  ///< kMove only: valve activity after settling
  ValveActivity activity{};     ///< see valve_activity.h (window as the Summary's)
  std::vector<std::string> warnings;  ///< one line each, printed and in the JSON
};

/// Judges trace, a run of spec.
RunMetrics run_metrics(const RunSpec& spec, const Trace& trace);

/// The targets a move run is commanded to, with the first row of each:
/// the setpoint (or move target) from row 0, then each re-target of the
/// sequence (a supervised campaign run: the master's return to the start).
struct MoveSegment {
  std::size_t first_row;
  double target_m;
};
std::vector<MoveSegment> move_segments(const RunSpec& spec);

/// The summary lines of m (one per move or section, then warnings).
void print_run_metrics(std::ostream& out, const RunMetrics& m);

/// The JSON "summary" object of m (without a trailing newline).
std::string run_metrics_json(const RunMetrics& m);

}  // namespace aquaservo::plant_sim
