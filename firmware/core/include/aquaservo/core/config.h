// Run-time controller configuration and its validation.
//
// The same limits guard the host command line and a configuration frame
// arriving at the target: firmware never uses a value it did not check.
#pragma once

#include <cstdint>

namespace aquaservo::core {

/// Where the controller's velocity and acceleration come from.
enum class Estimator : std::uint8_t {
  kMeasured = 0,        ///< section 4: sensors provide x2 and x3
  kObserver = 1,        ///< section 5: discrete Luenberger observer (default)
  kDifferentiator = 2,  ///< section 6: filtered numerical derivatives
};

/// True when e is one of the three estimators (a decoded byte may be any
/// value). Pure, interrupt-safe.
constexpr bool valid(Estimator e) {
  return static_cast<std::uint8_t>(e) <= static_cast<std::uint8_t>(Estimator::kDifferentiator);
}

/// Which state-feedback gain the loop applies.
enum class Design : std::uint8_t {
  kPaper = 0,     ///< the paper's continuous K = [0, -7.4074, 1.1235] (default)
  kDiscrete = 1,  ///< K placed for the sampled plant at e^(mu Ts)
};

/// How the current-form observer's gain is chosen (Estimator::kObserver).
enum class ObserverGain : std::uint8_t {
  kPoles = 0,   ///< the paper's pole placement at -600, -700, -800 rad/s (default)
  kKalman = 1,  ///< steady-state Kalman gain for the configured sensor noise (kalman.h)
};

/// Accepted ranges; shared by the CLI's error messages and the target.
struct ConfigLimits {
  static constexpr float kMinKpVPerM = 1.0f;      ///< below this the outer loop does nothing useful
  static constexpr float kMaxKpVPerM = 30000.0f;  ///< Routh limit with K is 37037 V/m
  static constexpr float kMinPfRadS = 1.0f;       ///< slower filters only add lag
  static constexpr float kMaxPfRadS = 3000.0f;    ///< below Nyquist, pi/Ts = 3141 rad/s
  static constexpr float kMinPositionM = 0.0f;    ///< cylinder stroke, retracted end
  static constexpr float kMaxPositionM = 0.5f;    ///< cylinder stroke, extended end
  static constexpr float kMaxDesignNoiseM = 0.01f;  ///< Kalman sigma and q: 1 cm, 2 % of the stroke
  /// Smallest Kalman measurement std sqrt(sigma^2 + q^2/12): 1 nm, below
  /// any sensor and above the point where the Riccati equation loses digits.
  static constexpr float kMinDesignStdM = 1e-9f;
  static constexpr float kMinDisturbanceVRtHz = 1e-6f;  ///< Kalman process noise, V/sqrt(Hz)
  static constexpr float kMaxDisturbanceVRtHz = 10.0f;  ///< the whole valve span per sqrt(Hz)
};

/// Everything the controller needs beyond the compiled-in design.
struct ControllerConfig {
  Estimator estimator = Estimator::kObserver;  ///< source of velocity and acceleration
  Design design = Design::kPaper;              ///< which state-feedback gain
  float kp_v_per_m = 2500.0f;    ///< outer proportional gain, volts per metre of error
  float pf_rad_s = 30.0f;        ///< differentiator filter bandwidth (section 6)
  float setpoint_m = 0.28f;      ///< position setpoint r
  bool observer_x0_given = false;  ///< false: observer starts at the first sample
  float observer_x0_m = 0.0f;    ///< observer initial position when given
  ObserverGain observer_gain = ObserverGain::kPoles;  ///< pole placement or Kalman
  float design_noise_std_m = 0.0f;   ///< Kalman: sensor noise sigma designed for, m
  float design_resolution_m = 0.0f;  ///< Kalman: converter step q designed for, m
  float disturbance_v_rt_hz = 1e-3f; ///< Kalman: process noise density, V/sqrt(Hz) (kalman.h)
};

/// Outcome of validate(); kOk or the first field out of range.
enum class ConfigError : std::uint8_t {
  kOk = 0,      ///< every field valid
  kEstimator,   ///< not one of the three estimators
  kDesign,      ///< not paper or discrete
  kKp,          ///< Kp outside [kMinKpVPerM, kMaxKpVPerM] or NaN
  kPf,          ///< p_f outside [kMinPfRadS, kMaxPfRadS] or NaN
  kSetpoint,    ///< setpoint outside the stroke or NaN
  kObserverX0,  ///< given observer start outside the stroke or NaN
  kObserverGain,  ///< not poles or kalman
  kDesignNoise,   ///< Kalman sigma or q outside [0, kMaxDesignNoiseM], or R too small
  kDisturbance,   ///< Kalman process noise outside its range
  kKalmanDesign,  ///< the Riccati solution did not converge (configure() only)
  kUnstable,    ///< fields in range, but the nominal closed loop is not stable at 1 kHz (stability.h)
  kSensorSpan,  ///< the position sensor's codes do not reach the axis's end stops (configure() with an axis only)
  kFixedRange,  ///< fixed-point loop: a bound of this design exceeds the compiled format's headroom (configure() only)
};

/// True when lo <= x <= hi; false for NaN, which fails every comparison.
constexpr bool in_range(float x, float lo, float hi) { return x >= lo && x <= hi; }

/// Checks every field, positions against [min_position_m, max_position_m]
/// (the stroke by default; a parameter set passes its soft limits); pure,
/// interrupt-safe.
constexpr ConfigError validate(const ControllerConfig& c,
                               float min_position_m = ConfigLimits::kMinPositionM,
                               float max_position_m = ConfigLimits::kMaxPositionM) {
  using L = ConfigLimits;
  if (!valid(c.estimator)) return ConfigError::kEstimator;
  if (static_cast<std::uint8_t>(c.design) > 1) return ConfigError::kDesign;
  if (!in_range(c.kp_v_per_m, L::kMinKpVPerM, L::kMaxKpVPerM)) return ConfigError::kKp;
  if (!in_range(c.pf_rad_s, L::kMinPfRadS, L::kMaxPfRadS)) return ConfigError::kPf;
  if (!in_range(c.setpoint_m, min_position_m, max_position_m)) return ConfigError::kSetpoint;
  if (c.observer_x0_given && !in_range(c.observer_x0_m, min_position_m, max_position_m))
    return ConfigError::kObserverX0;
  if (static_cast<std::uint8_t>(c.observer_gain) > 1) return ConfigError::kObserverGain;
  if (c.observer_gain == ObserverGain::kKalman) {
    if (!in_range(c.design_noise_std_m, 0.0f, L::kMaxDesignNoiseM) ||
        !in_range(c.design_resolution_m, 0.0f, L::kMaxDesignNoiseM))
      return ConfigError::kDesignNoise;
    const float r = c.design_noise_std_m * c.design_noise_std_m +
                    c.design_resolution_m * c.design_resolution_m / 12.0f;
    if (!(r >= L::kMinDesignStdM * L::kMinDesignStdM)) return ConfigError::kDesignNoise;
    if (!in_range(c.disturbance_v_rt_hz, L::kMinDisturbanceVRtHz, L::kMaxDisturbanceVRtHz))
      return ConfigError::kDisturbance;
  }
  return ConfigError::kOk;
}

}  // namespace aquaservo::core
