// The field table: one constexpr entry per member of ParamSet, giving its
// text key (units in the name), unit, kind, accepted range and default.
//
// Adding a setting is one member in ParamSet plus one entry here; the text
// parser, the range errors, `aquasim params`, the flash record and the link
// all iterate this table. Keys are part of the file format: never rename a
// key (three of them, plant.*, are read by tools outside the project).
#pragma once

#include <cstddef>
#include <cstdint>

#include "aquaservo/params/param_set.h"

namespace aquaservo::params {

/// How a field's value is stored and checked.
enum class Kind : std::uint8_t {
  kReal,    ///< double in [min, max]
  kChoice,  ///< enum stored as uint8; text is one of `choices`, value is the index
  kSign,    ///< double that is exactly -1 or +1
};

/// Names of a choice field, indexed by the stored value.
struct Choices {
  const char* const* names;  ///< names[i] is the text of value i
  std::uint8_t count;        ///< number of names
};

/// One field: everything the parser, validator and printer need.
struct Field {
  const char* key;        ///< text key, e.g. "plant.wn_rad_s"
  const char* unit;       ///< unit for messages ("rad/s", "-" for none)
  const char* help;       ///< one line for the reference and the default file
  Kind kind;              ///< storage and check
  double min;             ///< smallest accepted value (kReal)
  double max;             ///< largest accepted value (kReal)
  double ParamSet::*real;              ///< member for kReal and kSign, else nullptr
  std::uint8_t ParamSet::*index;       ///< member for kChoice, else nullptr
  Choices choices;                     ///< names for kChoice
  bool auto_ok = false;                ///< kReal that may also be kAuto ("auto"): plant-relative default
};

inline constexpr const char* kSensorKindNames[] = {"board", "analog", "digital"};
inline constexpr const char* kFeedbackNames[] = {"paper", "discrete"};
inline constexpr const char* kEstimatorNames[] = {"measured", "observer", "differentiator"};
inline constexpr const char* kObserverGainNames[] = {"poles", "kalman"};

/// Builds a kReal entry.
constexpr Field real(const char* key, const char* unit, double lo, double hi,
                     double ParamSet::*m, const char* help) {
  return {key, unit, help, Kind::kReal, lo, hi, m, nullptr, {nullptr, 0}};
}

/// Builds a kReal entry that may also be "auto" (kAuto): its value is then
/// the plant-relative default of design_defaults.h.
constexpr Field real_or_auto(const char* key, const char* unit, double lo, double hi,
                             double ParamSet::*m, const char* help) {
  return {key, unit, help, Kind::kReal, lo, hi, m, nullptr, {nullptr, 0}, true};
}

/// Builds a kChoice entry.
template <std::size_t N>
constexpr Field choice(const char* key, std::uint8_t ParamSet::*m, const char* const (&names)[N],
                       const char* help) {
  return {key, "-", help, Kind::kChoice, 0.0, static_cast<double>(N - 1), nullptr, m,
          {names, static_cast<std::uint8_t>(N)}};
}

/// Builds a kSign entry.
constexpr Field sign(const char* key, double ParamSet::*m, const char* help) {
  return {key, "-", help, Kind::kSign, -1.0, 1.0, m, nullptr, {nullptr, 0}};
}

/// Nyquist frequency of the 1 kHz loop, pi / 1 ms, rad/s: a pole beyond it
/// has no distinct discrete image and the design refuses it.
inline constexpr double kNyquistRadS = 3141.592653589793;

/// Every field, in file order. Ranges are physical plausibility bounds;
/// whether a combination can work is the design check's job (design_check.h).
inline constexpr Field kFields[] = {
    real("plant.kqa_m_per_s_per_v", "m/(s V)", 1e-4, 1.0, &ParamSet::plant_kqa_m_per_s_per_v,
         "hydraulic gain Kqa: steady piston speed per valve volt"),
    real("plant.wn_rad_s", "rad/s", 10.0, 2000.0, &ParamSet::plant_wn_rad_s,
         "hydraulic natural frequency wn"),
    real("plant.damping", "-", 0.005, 2.0, &ParamSet::plant_damping,
         "hydraulic damping ratio delta"),
    real("stroke.min_m", "m", -2.0, 2.0, &ParamSet::stroke_min_m,
         "retracted end stop, sensor coordinates"),
    real("stroke.max_m", "m", -2.0, 2.0, &ParamSet::stroke_max_m,
         "extended end stop, sensor coordinates (above stroke.min_m)"),
    real("limits.soft_min_m", "m", -2.0, 2.0, &ParamSet::soft_min_m,
         "lowest accepted setpoint (inside the stroke)"),
    real("limits.soft_max_m", "m", -2.0, 2.0, &ParamSet::soft_max_m,
         "highest accepted setpoint (inside the stroke, above limits.soft_min_m)"),
    choice("sensor.kind", &ParamSet::sensor_kind, kSensorKindNames,
           "board: the board's converter scaling; analog (ADC) or digital (encoder): the two keys below"),
    real("sensor.m_per_count", "m", 1e-10, 1e-3, &ParamSet::sensor_m_per_count,
         "position per sensor count (analog, digital)"),
    real("sensor.offset_m", "m", -2.0, 2.0, &ParamSet::sensor_offset_m,
         "position at sensor count 0 (analog, digital)"),
    real("sensor.noise_std_m", "m", 0.0, 0.01, &ParamSet::sensor_noise_std_m,
         "expected position noise, one standard deviation"),
    real("valve.supply_limit_v", "V", 0.1, 10.0, &ParamSet::valve_supply_limit_v,
         "valve command saturation (the card accepts +/-10 V)"),
    sign("valve.sign", &ParamSet::valve_sign,
         "+1: positive volts extend the piston; -1: valve wired reversed"),
    real("valve.extend_retract_ratio", "-", 0.5, 2.0, &ParamSet::valve_extend_retract_ratio,
         "flow gain extending / retracting (single rod: about sqrt(A1/A2)); the loop evens it out "
         "by scaling the valve command by direction (1: off)"),
    real("valve.bandwidth_hz", "Hz", 0.0, 1000.0, &ParamSet::valve_bandwidth_hz,
         "valve -90 deg frequency (data sheet); a second-order spool in the plant and in the "
         "design check (0: ideal valve, the paper's)"),
    real("valve.damping", "-", 0.1, 2.0, &ParamSet::valve_damping,
         "valve damping ratio of the second-order spool (0.7: a typical servo valve's response)"),
    real("valve.null_offset_v", "V", -1.0, 1.0, &ParamSet::valve_null_offset_v,
         "added to the loop's valve command: the command that holds the axis at rest "
         "(aquasim board null-offset measures it; 0: off)"),
    real("valve.deadband_v", "V", 0.0, 2.0, &ParamSet::valve_deadband_v,
         "overlap compensation of a valve with a deadband around its null: a non-zero command is "
         "pushed out by this many volts in its own direction (0: off, for a zero-lap valve)"),
    choice("design.feedback", &ParamSet::design_feedback, kFeedbackNames,
           "paper: continuous K on the sampled loop; discrete: K placed at z = e^(s Ts)"),
    choice("design.estimator", &ParamSet::design_estimator, kEstimatorNames,
           "source of velocity and acceleration"),
    real_or_auto("design.kp_v_per_m", "V/m", 1.0, 30000.0, &ParamSet::design_kp_v_per_m,
         "outer proportional gain Kp (auto: the paper's 2500 scaled to the plant's loop gain)"),
    real("design.integral_rad_s", "rad/s", 0.0, 20.0, &ParamSet::design_integral_rad_s,
         "outer-loop integral action wi: the setpoint is trimmed by wi x the integral of r - y "
         "while r - y is within 0.5 mm (0: off, the paper's P outer loop)"),
    real_or_auto("design.feedback_pole1_rad_s", "rad/s", -100000.0, 0.0,
         &ParamSet::design_feedback_pole1_rad_s, "state-feedback pole 1 (real, s-plane; auto: -100 x wn/180)"),
    real_or_auto("design.feedback_pole2_rad_s", "rad/s", -100000.0, 0.0,
         &ParamSet::design_feedback_pole2_rad_s, "state-feedback pole 2 (real, s-plane; auto: -300 x wn/180)"),
    real_or_auto("design.feedback_pole3_rad_s", "rad/s", -100000.0, 0.0,
         &ParamSet::design_feedback_pole3_rad_s,
         "state-feedback pole 3 (real, s-plane; 0 keeps the integrator; auto: 0)"),
    real_or_auto("design.observer_pole1_rad_s", "rad/s", -100000.0, 0.0,
         &ParamSet::design_observer_pole1_rad_s, "observer pole 1 (real, s-plane; auto: -600 x wn/180)"),
    real_or_auto("design.observer_pole2_rad_s", "rad/s", -100000.0, 0.0,
         &ParamSet::design_observer_pole2_rad_s, "observer pole 2 (real, s-plane; auto: -700 x wn/180)"),
    real_or_auto("design.observer_pole3_rad_s", "rad/s", -100000.0, 0.0,
         &ParamSet::design_observer_pole3_rad_s, "observer pole 3 (real, s-plane; auto: -800 x wn/180)"),
    real("design.differentiator_bandwidth_rad_s", "rad/s", 1.0, 3000.0,
         &ParamSet::design_differentiator_bandwidth_rad_s,
         "filtered-differentiator bandwidth p_f (below Nyquist, 3141 rad/s)"),
    choice("design.observer_gain", &ParamSet::design_observer_gain, kObserverGainNames,
           "observer gain: the observer poles above, or the steady-state Kalman gain"),
    real("design.kalman_noise_std_m", "m", 0.0, 0.01, &ParamSet::design_kalman_noise_std_m,
         "Kalman: position noise sigma designed for"),
    real("design.kalman_resolution_m", "m", 0.0, 0.01, &ParamSet::design_kalman_resolution_m,
         "Kalman: converter step q designed for (R = sigma^2 + q^2/12 >= (1 nm)^2)"),
    real_or_auto("design.kalman_disturbance_v_rt_hz", "V/sqrt(Hz)", 1e-6, 10.0,
         &ParamSet::design_kalman_disturbance_v_rt_hz,
         "Kalman: process noise, an equivalent valve-input disturbance density "
         "(auto: 1e-3 x 0.01 / Kqa, the paper's velocity disturbance)"),
    real("check.min_gain_margin_db", "dB", 0.0, 40.0, &ParamSet::check_min_gain_margin_db,
         "design check: smallest gain margin at the plant input (valve and 1-tick delay included)"),
    real("check.min_phase_margin_deg", "deg", 0.0, 90.0, &ParamSet::check_min_phase_margin_deg,
         "design check: smallest phase margin at the plant input (valve and 1-tick delay included)"),
    real("check.max_valve_noise_fraction", "-", 0.001, 1.0, &ParamSet::check_max_valve_noise_fraction,
         "design check: largest rms valve command from sensor.noise_std_m, fraction of "
         "valve.supply_limit_v"),
    real("check.min_dominant_per_wn", "-", 0.0, 1.0, &ParamSet::check_min_dominant_per_wn,
         "design check: the slowest closed-loop pole's decay rate -Re(s) at least this x the "
         "design's reach min(wn, 565.5 rad/s, 2 pi valve.bandwidth_hz)"),
};

/// Number of fields.
inline constexpr std::size_t kFieldCount = sizeof(kFields) / sizeof(kFields[0]);

/// Reads field f of p as a double (a choice reads as its index). Pure.
constexpr double get(const ParamSet& p, const Field& f) {
  return f.kind == Kind::kChoice ? static_cast<double>(p.*(f.index)) : p.*(f.real);
}

/// Writes v into field f of p without checking it (check_value() first).
/// A choice value that is not an index 0..254 is stored as 255, which no
/// choice accepts, so the set cannot pass validate() by accident.
constexpr void set(ParamSet& p, const Field& f, double v) {
  if (f.kind == Kind::kChoice)
    p.*(f.index) = v >= 0.0 && v <= 254.0 && v == static_cast<double>(static_cast<std::uint8_t>(v))
                       ? static_cast<std::uint8_t>(v)
                       : std::uint8_t{255};
  else
    p.*(f.real) = v;
}

/// Equal C strings (constexpr, no libc).
constexpr bool same_key(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

/// Index of the field with this key, or kFieldCount. Pure.
constexpr std::size_t find_field(const char* key) {
  for (std::size_t i = 0; i < kFieldCount; ++i)
    if (same_key(kFields[i].key, key)) return i;
  return kFieldCount;
}

}  // namespace aquaservo::params
