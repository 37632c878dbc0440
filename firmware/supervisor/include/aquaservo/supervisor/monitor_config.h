// Monitor configuration: per monitor a threshold, a debounce in ticks and a
// reaction, plus the supervisor-wide values (soft stroke limits, innovation
// scale). Validated like every other configuration value: the same checks
// guard the host command line and a configuration frame at the target.
#pragma once

#include <array>
#include <cstdint>

#include "aquaservo/supervisor/fault_code.h"

namespace aquaservo::supervisor {

/// One monitor's settings. Units of threshold depend on the monitor (see
/// SupervisorConfig). A violating tick adds 2 to the monitor's persistence
/// counter and a clean tick subtracts 1 (floor 0); the fault trips when the
/// counter reaches 2 debounce_ticks (persistence.h). Counting rather than
/// "true for T" also catches a fault that oscillates in and out of its window. The link
/// monitor is the exception: any valid command resets its counter.
struct MonitorConfig {
  bool enabled = true;                   ///< false: the monitor never trips (refused for position input)
  float threshold = 0.0f;                ///< the monitor's limit, unit per monitor
  std::uint16_t debounce_ticks = 1;      ///< violating ticks (net) before the fault trips, >= 1
  Reaction reaction = Reaction::kDisable;  ///< fault state reached
};

/// Everything the supervisor needs. Defaults are documented with their
/// reasons in docs/supervisor.md; default_config() gives them.
struct SupervisorConfig {
  /// Per monitor, indexed by Monitor. Threshold units:
  ///   kPositionInput  unused (0)
  ///   kFrozenSensor   metres the supervision observer travels while the code stays unchanged
  ///   kInnovation     noise floor of the supervision observer's residual test, in
  ///                   std devs of the sensor noise (motion_model.h)
  ///   kFollowingError window half-width, metres
  ///   kStrokeLimit    metres beyond a soft limit tolerated (0: at the limit);
  ///                   at most half the way from either soft limit to its end stop
  ///   kValveOutput    DAC read-back difference tolerated, counts
  ///   kOverrun        compute time as a fraction of the period (1: the period)
  ///   kMissedTicks    ticks missed in a row that count as a violation
  ///   kLinkTimeout    unused (0); debounce_ticks is the timeout
  ///   kValveDirection metres travelled against a sustained valve command (CUSUM level)
  std::array<MonitorConfig, kMonitorCount> monitors{};
  float stroke_min_m = 0.0f;            ///< retracted end stop, metres (the axis's parameter set)
  float stroke_max_m = 0.5f;            ///< extended end stop, metres (the axis's parameter set)
  float soft_min_m = 0.0f;              ///< lower soft stroke limit, metres
  float soft_max_m = 0.5f;              ///< upper soft stroke limit, metres
  float following_speed_mps = 0.05f;    ///< slowest speed the tube reference moves toward r
  float innovation_sigma_m = 1e-6f;     ///< kept for the wire; no monitor uses it since issue 16
  float innovation_drift = 4.0f;        ///< kept for the wire; no monitor uses it since issue 16
  /// Declared sensor noise std dev, metres (an upper bound): the residual
  /// test's noise floor. At most SupervisorLimits::kMaxSupervisedNoiseM.
  float sensor_noise_m = 0.0f;
};

/// Outcome of validate(): kOk or what is wrong, with the monitor it concerns.
enum class SupervisorConfigError : std::uint8_t {
  kOk = 0,
  kThreshold,       ///< a threshold NaN or outside its range
  kDebounce,        ///< debounce_ticks 0 or above kMaxDebounceTicks
  kReaction,        ///< not HOLD or DISABLE, or HOLD where holding is unsafe
  kDisabledMonitor, ///< the position-input monitor may not be switched off
  kSoftLimits,      ///< stroke or soft limits NaN, out of order or outside the stroke
  kFollowingSpeed,  ///< following_speed_mps NaN or outside (0, valve speed limit]
  kInnovationScale, ///< innovation_sigma_m or innovation_drift NaN or out of range
  kSensorNoise,     ///< sensor_noise_m NaN or outside [0, kMaxSupervisedNoiseM]
};

/// Validation result: error and, for per-monitor errors, which monitor.
struct SupervisorConfigCheck {
  SupervisorConfigError error = SupervisorConfigError::kOk;  ///< kOk or the first problem
  Monitor monitor = Monitor::kCount;                          ///< the monitor concerned, kCount if none
};

/// Accepted ranges of the supervisor configuration.
struct SupervisorLimits {
  static constexpr std::uint16_t kMaxDebounceTicks = 10000;  ///< 10 s at 1 kHz (2x fits the 16-bit counter)
  /// Widest stroke a parameter set may give (stroke.min_m / stroke.max_m
  /// of the field table), metres; each axis's own end stops are
  /// SupervisorConfig::stroke_min_m / stroke_max_m.
  static constexpr float kStrokeLowestM = -2.0f;
  static constexpr float kStrokeHighestM = 2.0f;  ///< see kStrokeLowestM
  static constexpr float kValveSpeedLimitMps = 0.1f;         ///< Kqa * 10 V at the nominal plant
  /// Largest declared sensor noise that can be supervised, metres: 6 sigma
  /// of it (the residual test's floor) stays under 0.3 mm, so an offset of
  /// 0.5 mm is still told from noise (issue 16).
  static constexpr float kMaxSupervisedNoiseM = 50.0e-6f;
  /// Upper bound of each monitor's threshold. The lower bound is 0, or 1
  /// for kOverrun and kMissedTicks; an upper bound of 0 means "unused,
  /// must be 0".
  static constexpr std::array<float, kMonitorCount> kMaxThreshold{
      0.0f,      // position input: unused
      0.5f,      // frozen: travel, m
      1.0e6f,    // innovation: CUSUM level
      0.5f,      // following window, m
      0.05f,     // stroke tolerance, m
      1.0e6f,    // valve read-back, counts
      100.0f,    // overrun, fraction of the period
      10000.0f,  // missed ticks in a row
      0.0f,      // link: unused
      0.05f,     // valve direction: travel against the command, m
  };
};

/// True when lo <= x <= hi; false for NaN.
constexpr bool within(float x, float lo, float hi) { return x >= lo && x <= hi; }

/// True where a HOLD reaction is unsafe: holding needs a trustworthy
/// position and a valve that follows its command.
constexpr bool hold_forbidden(Monitor m) {
  return m == Monitor::kPositionInput || m == Monitor::kFrozenSensor ||
         m == Monitor::kInnovation || m == Monitor::kValveOutput || m == Monitor::kValveDirection;
}

/// Checks every field; pure, interrupt-safe.
constexpr SupervisorConfigCheck validate(const SupervisorConfig& c) {
  using L = SupervisorLimits;
  using E = SupervisorConfigError;
  for (std::size_t i = 0; i < kMonitorCount; ++i) {
    const Monitor m = static_cast<Monitor>(i);
    const MonitorConfig& mc = c.monitors[i];
    const float lo = (m == Monitor::kOverrun || m == Monitor::kMissedTicks) ? 1.0f : 0.0f;
    const float hi = L::kMaxThreshold[i] < lo ? lo : L::kMaxThreshold[i];
    if (!within(mc.threshold, lo, hi) &&
        !(L::kMaxThreshold[i] == 0.0f && mc.threshold == 0.0f))
      return {E::kThreshold, m};
    if (mc.debounce_ticks < 1 || mc.debounce_ticks > L::kMaxDebounceTicks) return {E::kDebounce, m};
    const auto r = static_cast<std::uint8_t>(mc.reaction);
    if (r > 1 || (mc.reaction == Reaction::kHold && hold_forbidden(m))) return {E::kReaction, m};
    if (!mc.enabled && m == Monitor::kPositionInput) return {E::kDisabledMonitor, m};
  }
  if (!within(c.stroke_min_m, L::kStrokeLowestM, L::kStrokeHighestM) ||
      !within(c.stroke_max_m, L::kStrokeLowestM, L::kStrokeHighestM) || !(c.stroke_min_m < c.stroke_max_m) ||
      !within(c.soft_min_m, c.stroke_min_m, c.stroke_max_m) ||
      !within(c.soft_max_m, c.stroke_min_m, c.stroke_max_m) || !(c.soft_min_m < c.soft_max_m))
    return {E::kSoftLimits, Monitor::kStrokeLimit};
  // The stroke monitor trips at soft limit + tolerance; the piston still
  // travels while the fault reaction closes the valve, so the trip point
  // keeps at least as far again from the end stop (docs/supervisor.md).
  const float stroke_tolerance_m = c.monitors[static_cast<std::size_t>(Monitor::kStrokeLimit)].threshold;
  if (!(2.0f * stroke_tolerance_m <= c.soft_min_m - c.stroke_min_m) ||
      !(2.0f * stroke_tolerance_m <= c.stroke_max_m - c.soft_max_m))
    return {E::kThreshold, Monitor::kStrokeLimit};
  if (!(c.following_speed_mps > 0.0f) || !(c.following_speed_mps <= L::kValveSpeedLimitMps))
    return {E::kFollowingSpeed, Monitor::kFollowingError};
  if (!within(c.innovation_sigma_m, 1e-9f, 0.01f) || !within(c.innovation_drift, 1.0f, 100.0f))
    return {E::kInnovationScale, Monitor::kInnovation};
  if (!within(c.sensor_noise_m, 0.0f, L::kMaxSupervisedNoiseM)) return {E::kSensorNoise, Monitor::kInnovation};
  return {};
}

}  // namespace aquaservo::supervisor
