// One axis's parameter set: the plant it was identified as, its stroke and
// soft limits, its position sensor, its valve and the controller design.
//
// Plain data of fixed size, the same struct on the host and on the target.
// Every field is described by exactly one entry of the field table
// (field_table.h: key, unit, range, default); the defaults below are the
// paper's actuator and design. Nothing here is trusted before validate()
// (validate.h) has accepted it.
#pragma once

#include <cstdint>

namespace aquaservo::params {

/// Value of a design field left to its plant-relative default ("auto" in a
/// file). A finite number outside every such field's range, so it travels
/// over the link and into flash as any value does; the parser makes it only
/// from the text "auto".
inline constexpr double kAuto = 1e30;

/// Default smallest gain margin of the design check, dB (docs/design.md).
inline constexpr double kCheckMinGainMarginDb = 4.0;

/// Default smallest decay of the slowest closed-loop pole, as a fraction
/// of the design's reach (design_defaults.h design_reach_rad_s()); the
/// family's slowest accepted design decays at 0.043 x its reach
/// (docs/design.md).
inline constexpr double kCheckMinDominantPerReach = 0.04;

/// How the position sensor reports the piston position.
enum class SensorKind : std::uint8_t {
  kBoard = 0,    ///< the board's own converter scaling (hal position_scale()); default
  kAnalog = 1,   ///< potentiometer/LVDT through the ADC: sensor.offset_m + code x sensor.m_per_count
  kDigital = 2,  ///< absolute digital encoder: sensor.offset_m + count x sensor.m_per_count
};

/// Which state-feedback gain the loop applies (core::Design, same values).
enum class FeedbackDesign : std::uint8_t {
  kPaper = 0,     ///< continuous Ackermann K applied to the sampled loop
  kDiscrete = 1,  ///< K placed for the sampled plant at z = e^(s Ts)
};

/// Source of velocity and acceleration (core::Estimator, same values).
enum class EstimatorKind : std::uint8_t {
  kMeasured = 0,
  kObserver = 1,
  kDifferentiator = 2,
};

/// Every setting of one axis. Units are in the member names; the field
/// table gives each member its text key, range and default. Choice fields
/// are stored as their uint8 index so every field is reached through one of
/// two member-pointer types; the accessors below give them their enum type.
struct ParamSet {
  // plant: G(s) = Kqa wn^2 / (s (s^2 + 2 delta wn s + wn^2))
  double plant_kqa_m_per_s_per_v = 0.01;  ///< steady piston speed per valve volt
  double plant_wn_rad_s = 180.0;          ///< hydraulic natural frequency
  double plant_damping = 0.1;             ///< hydraulic damping ratio

  // stroke and soft limits (sensor coordinates, metres)
  double stroke_min_m = 0.0;       ///< retracted end stop
  double stroke_max_m = 0.5;       ///< extended end stop
  double soft_min_m = 0.0;         ///< lowest commanded position
  double soft_max_m = 0.5;         ///< highest commanded position

  // position sensor
  std::uint8_t sensor_kind = 0;                     ///< SensorKind: board, analog or digital
  /// Scale (analog/digital): 0.5 m over 2^30 counts, written as the decimal
  /// of the float the axis stores (0.5 / 2^30 exactly as a float), so a
  /// parameter file prints it as typed.
  double sensor_m_per_count = 4.656613e-10;
  double sensor_offset_m = 0.0;                     ///< position at code 0
  double sensor_noise_std_m = 0.0;                  ///< expected white noise, 1 sigma

  // valve
  double valve_supply_limit_v = 10.0;  ///< command saturation, volts
  double valve_sign = 1.0;             ///< +1: positive volts extend; -1: wired reversed
  double valve_extend_retract_ratio = 1.0;  ///< flow gain extending / retracting (1: no compensation)
  double valve_bandwidth_hz = 0.0;     ///< -90 deg frequency of the spool; 0: ideal valve
  double valve_damping = 0.7;          ///< spool damping ratio (second-order valve)
  double valve_null_offset_v = 0.0;    ///< added at the loop's output, volts (0: off)
  double valve_deadband_v = 0.0;       ///< overlap compensation, volts (0: off)

  // design
  std::uint8_t design_feedback = 0;   ///< FeedbackDesign: paper or discrete K
  std::uint8_t design_estimator = 1;  ///< EstimatorKind: velocity/acceleration source
  // Kp and the six poles default to kAuto: the paper's value scaled to the
  // plant (design_defaults.h; exactly 2500, -100, -300, 0, -600, -700,
  // -800 for the paper's plant).
  double design_kp_v_per_m = kAuto;            ///< outer proportional gain
  double design_integral_rad_s = 0.0;          ///< outer-loop integral action wi (0: off)
  double design_feedback_pole1_rad_s = kAuto;  ///< state-feedback poles (real, s-plane)
  double design_feedback_pole2_rad_s = kAuto;
  double design_feedback_pole3_rad_s = kAuto;  ///< 0 keeps the integrator for the Kp loop
  double design_observer_pole1_rad_s = kAuto;  ///< Luenberger observer poles (real)
  double design_observer_pole2_rad_s = kAuto;
  double design_observer_pole3_rad_s = kAuto;
  double design_differentiator_bandwidth_rad_s = 30.0;  ///< section 6 filter p_f
  std::uint8_t design_observer_gain = 0;       ///< core::ObserverGain: poles or kalman
  double design_kalman_noise_std_m = 0.0;      ///< Kalman: sensor noise sigma designed for
  double design_kalman_resolution_m = 0.0;     ///< Kalman: converter step q designed for
  /// Kalman: process noise density; auto: 1e-3 x (0.01 / Kqa) V/sqrt(Hz),
  /// the paper's density at its Kqa as the same velocity disturbance
  /// (design_defaults.h).
  double design_kalman_disturbance_v_rt_hz = kAuto;

  // Limits of the design check (docs/design.md, "The design check").
  double check_min_gain_margin_db = kCheckMinGainMarginDb;    ///< at the plant input
  double check_min_phase_margin_deg = 45.0;                   ///< at the plant input
  double check_max_valve_noise_fraction = 0.1;  ///< rms valve noise / valve.supply_limit_v
  /// Slowest closed-loop decay -Re(s) / the design's reach (the smallest of
  /// wn, the sampling cap 565.5 rad/s and the valve's 2 pi bandwidth_hz).
  double check_min_dominant_per_wn = kCheckMinDominantPerReach;

  // Monitor and motion settings (issues 8 and 10) are added here, each
  // with one entry in kFields.
};

// The default sensor scale is 0.5 m / 2^30 counts in the axis's float.
static_assert(static_cast<float>(ParamSet{}.sensor_m_per_count) == 0.5f / 1073741824.0f);

/// The sensor kind of a validated set.
constexpr SensorKind sensor_kind(const ParamSet& p) { return static_cast<SensorKind>(p.sensor_kind); }
/// The feedback design of a validated set.
constexpr FeedbackDesign feedback(const ParamSet& p) {
  return static_cast<FeedbackDesign>(p.design_feedback);
}
/// The estimator of a validated set.
constexpr EstimatorKind estimator(const ParamSet& p) {
  return static_cast<EstimatorKind>(p.design_estimator);
}

}  // namespace aquaservo::params
