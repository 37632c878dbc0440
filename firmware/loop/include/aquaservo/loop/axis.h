// One axis as its parameter set mounts it (stroke, soft limits, valve
// wiring, sensor scaling) and the stroke supervision that follows from it:
// the supervisor's soft limits and end stops come from the axis, so a
// cylinder whose stroke is not the compiled-in 0..0.5 m is watched against
// its own end stops (issue 16, "The stroke monitor ignores the parameter set").
#pragma once

#include "aquaservo/core/config.h"
#include "aquaservo/supervisor/defaults.h"

namespace aquaservo::loop {

/// How one axis is mounted, from its parameter set: its stroke (end
/// stops), where setpoints may go (the soft limits), how the valve is wired
/// and, optionally, the position sensor's own scaling instead of the
/// board's. The defaults are the compiled-in axis (0..0.5 m).
struct Axis {
  float stroke_min_m = core::ConfigLimits::kMinPositionM;    ///< retracted end stop
  float stroke_max_m = core::ConfigLimits::kMaxPositionM;    ///< extended end stop
  float setpoint_min_m = core::ConfigLimits::kMinPositionM;  ///< lowest accepted setpoint (soft limit)
  float setpoint_max_m = core::ConfigLimits::kMaxPositionM;  ///< highest accepted setpoint (soft limit)
  float valve_sign = 1.0f;  ///< +1, or -1 for a valve wired reversed (applied at the output)
  /// Direction compensation of a single-rod cylinder's flow gain, applied
  /// at the output before the sign: u > 0 (extend) x valve_extend_scale,
  /// u < 0 x valve_retract_scale. 1 and 1 (the default) change no bit.
  float valve_extend_scale = 1.0f;
  float valve_retract_scale = 1.0f;  ///< see valve_extend_scale
  /// Null offset, volts, added to the command after the direction
  /// compensation (the command that holds the axis at rest; measured by the
  /// technician's null-offset function). 0 (the default) changes no bit.
  float valve_null_offset_v = 0.0f;
  /// Overlap compensation, volts: a command u != 0 becomes u + sign(u) x
  /// this before the null offset, so the spool jumps the valve's deadband.
  /// 0 (the default, a zero-lap valve) changes no bit.
  float valve_deadband_v = 0.0f;
  /// Optional integral action of the outer loop, as a setpoint trim: each
  /// setpoint-mode tick with |r - y| < integral_band_m the trim grows by
  /// integral_per_tick (r - y), bounded by +-integral_limit_m, and the
  /// controller is given r + trim (the paper's law is unchanged; it is
  /// Kp (r - y) + Kp wi integral(r - y) - K xh). 0 (the default): off, and
  /// the setpoint is never touched.
  float integral_per_tick = 0.0f;
  float integral_band_m = 0.0f;   ///< see integral_per_tick
  float integral_limit_m = 0.0f;  ///< see integral_per_tick
  bool sensor_scale_given = false;  ///< true: position = sensor_offset_m + code x sensor_m_per_count
  float sensor_m_per_count = 0.0f;  ///< sensor scale when given
  float sensor_offset_m = 0.0f;     ///< sensor offset when given
};

/// How far, metres, an end stop may lie beyond the last position the
/// sensor's codes read when a parameter set is applied (configure() with an
/// axis refuses more: kSensorSpan): 1 mm, the slack the host's PIL check
/// allows a target's ADC against the stroke.
inline constexpr double kSensorSpanSlackM = 1e-3;

/// Margin the supervisor's soft limits keep from an end stop, metres:
/// 2 mm (the compiled-in axis's 0.002 / 0.498 m), at most 1 % of the stroke.
/// Why: the stroke monitor trips at the soft limit (plus its tolerance, see
/// SupervisorLimits), and the piston needs room to stop before the end stop.
constexpr double stroke_margin_m(const Axis& a) {
  const double span_m = static_cast<double>(a.stroke_max_m) - static_cast<double>(a.stroke_min_m);
  return span_m * 0.01 < 0.002 ? span_m * 0.01 : 0.002;
}

/// Writes a's stroke and soft limits into c: the end stops as they are,
/// the soft limits as the axis's setpoint range pulled at least
/// stroke_margin_m() inside the end stops (unchanged where that would
/// leave no range), and the stroke tolerance cut to what the end stops
/// leave room for. Configure time only (double arithmetic); the
/// compiled-in Axis{} gives default_config()'s 0.002 / 0.498 m exactly.
constexpr void apply_stroke(const Axis& a, supervisor::SupervisorConfig& c) {
  const double margin_m = stroke_margin_m(a);
  const double inner_lo_m = static_cast<double>(a.stroke_min_m) + margin_m;
  const double inner_hi_m = static_cast<double>(a.stroke_max_m) - margin_m;
  const double set_lo_m = static_cast<double>(a.setpoint_min_m);
  const double set_hi_m = static_cast<double>(a.setpoint_max_m);
  const double lo_m = set_lo_m > inner_lo_m ? set_lo_m : inner_lo_m;
  const double hi_m = set_hi_m < inner_hi_m ? set_hi_m : inner_hi_m;
  c.stroke_min_m = a.stroke_min_m;
  c.stroke_max_m = a.stroke_max_m;
  c.soft_min_m = static_cast<float>(lo_m < hi_m ? lo_m : set_lo_m);
  c.soft_max_m = static_cast<float>(lo_m < hi_m ? hi_m : set_hi_m);
  // A stroke tolerance the new end stops do not leave room for is cut to
  // the largest one they do (half the way from a soft limit to its end stop).
  float& tolerance_m = c.monitors[static_cast<std::size_t>(supervisor::Monitor::kStrokeLimit)].threshold;
  const float room_lo_m = 0.5f * (c.soft_min_m - c.stroke_min_m);
  const float room_hi_m = 0.5f * (c.stroke_max_m - c.soft_max_m);
  const float room_m = room_lo_m < room_hi_m ? room_lo_m : room_hi_m;
  if (tolerance_m > room_m) tolerance_m = room_m;
}

/// The supervisor configuration c with a's stroke applied (apply_stroke()).
constexpr supervisor::SupervisorConfig with_stroke(supervisor::SupervisorConfig c, const Axis& a) {
  apply_stroke(a, c);
  return c;
}

// The compiled-in axis changes no bit of the supervisor's defaults.
static_assert(with_stroke(supervisor::default_config(), Axis{}).soft_min_m == supervisor::default_config().soft_min_m &&
              with_stroke(supervisor::default_config(), Axis{}).soft_max_m == supervisor::default_config().soft_max_m &&
              with_stroke(supervisor::default_config(), Axis{}).stroke_max_m == supervisor::default_config().stroke_max_m);

}  // namespace aquaservo::loop
