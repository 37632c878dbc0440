// The identification experiment the loop runs in place of the controller:
// a low-gain proportional hold, stable for every plant the parameter set
// accepts, plus a PRBS excitation; stopped (valve to 0 V) at the end of its
// duration or as soon as the position leaves the soft limits. Pure: the
// shell feeds it the measured position each tick (read -> step -> write).
#pragma once

#include <cstdint>

#include "aquaservo/ident/prbs.h"
#include "aquaservo/params/field_table.h"

namespace aquaservo::ident {

/// Field of the table with this key (compile time).
constexpr const params::Field& field(const char* key) {
  for (const params::Field& f : params::kFields) {
    const char* a = f.key;
    const char* b = key;
    while (*a != '\0' && *a == *b) { ++a; ++b; }
    if (*a == *b) return f;
  }
  return params::kFields[0];
}

/// Hold gain, V/m. u = -Kp y closes s^3 + 2 delta wn s^2 + wn^2 s + Kqa wn^2 Kp,
/// stable (Routh) iff Kp < 2 delta wn / Kqa; half the smallest bound over
/// the accepted ranges (lowest delta and wn, highest Kqa) is stable for
/// every accepted plant. At 1 kHz the sampled loop keeps that margin: the
/// loop's crossover Kp Kqa is far below the sample rate.
inline constexpr float kHoldKpVPerM = static_cast<float>(
    0.5 * 2.0 * field("plant.damping").min * field("plant.wn_rad_s").min /
    field("plant.kqa_m_per_s_per_v").max);

/// Why the experiment is not (or no longer) driving the valve.
enum class IdentState : std::uint8_t {
  kRunning = 0,   ///< driving: hold + excitation
  kDone = 1,      ///< duration elapsed
  kSoftLimit = 2, ///< position left [soft_min_m, soft_max_m]: stopped
};

/// Settings of one experiment; validated by valid() before use.
struct IdentConfig {
  float hold_m = 0.25f;            ///< position held (start of the experiment), m
  // Defaults (docs/identification.md): a PRBS of a fifth of the bias, so
  // the piston never reverses inside a bias half-period and Coulomb
  // friction stays a constant force there; two bias levels (0.8 and
  // 1.6 V) and 20 s, so the fit can tell the opening's damping from the
  // null's through 5 um sensor noise.
  float amplitude_v = 0.16f;       ///< PRBS amplitude, volts
  float bias_v = 0.8f;             ///< sliding bias: +bias, -bias, ... volts (0: none)
  std::uint32_t bias_half_ticks = 500;  ///< ticks per bias half-period
  /// Every second bias period runs at bias_v x this (1: one level). Two
  /// levels let the fit separate the damping the valve's opening adds
  /// (its flow-pressure coefficient) from the damping at the null.
  float bias_level_ratio = 2.0f;
  std::uint32_t bit_ticks = 8;     ///< PRBS bit length, ticks (energy up to ~55 Hz)
  std::uint32_t duration_ticks = 20000;  ///< experiment length, ticks (20 s at 1 kHz)
  float soft_min_m = 0.05f;        ///< stop below this position, m
  float soft_max_m = 0.45f;        ///< stop above this position, m
  float limit_v = 10.0f;           ///< valve saturation, volts
  std::uint32_t seed = 1;          ///< PRBS phase (logged by the caller)
};

/// True when every field is usable: hold inside the soft limits, amplitude
/// in (0, limit], 1..100 ticks per bit, 1..60000 ticks. Pure.
constexpr bool valid(const IdentConfig& c) {
  return c.soft_min_m < c.soft_max_m && c.hold_m > c.soft_min_m && c.hold_m < c.soft_max_m &&
         c.amplitude_v > 0.0f && c.limit_v > 0.0f && c.amplitude_v + c.bias_v * c.bias_level_ratio <= c.limit_v && c.bias_v >= 0.0f &&
         c.bias_half_ticks >= 1 && c.bias_level_ratio >= 1.0f && c.bias_level_ratio <= 10.0f &&
         c.limit_v <= 10.0f && c.bit_ticks >= 1 && c.bit_ticks <= 100 &&
         c.duration_ticks >= 1 && c.duration_ticks <= 60000;
}

/// One tick's output.
struct IdentOutput {
  float valve_v;     ///< command, volts (0 once stopped)
  IdentState state;  ///< running, done or stopped by the soft limits
};

/// The experiment. Not interrupt-safe to share: one instance per loop.
class IdentExperiment {
 public:
  /// c must have passed valid().
  constexpr explicit IdentExperiment(const IdentConfig& c)
      : c_(c), prbs_(c.amplitude_v, c.bit_ticks, c.seed) {}

  /// One control period: u = sat(Kp (hold - y) + e_k) while running. O(1).
  constexpr IdentOutput step(float position_m) {
    if (state_ == IdentState::kRunning) {
      if (!(position_m >= c_.soft_min_m && position_m <= c_.soft_max_m))
        state_ = IdentState::kSoftLimit;  // NaN stops too
      else if (tick_ >= c_.duration_ticks)
        state_ = IdentState::kDone;
    }
    if (state_ != IdentState::kRunning) return {0.0f, state_};
    const std::uint32_t half = tick_ / c_.bias_half_ticks;
    const float level = (half / 2u) % 2u == 0u ? c_.bias_v : c_.bias_v * c_.bias_level_ratio;
    const float bias = half % 2u == 0u ? level : -level;
    float u = kHoldKpVPerM * (c_.hold_m - position_m) + bias + prbs_.step();
    u = u > c_.limit_v ? c_.limit_v : (u < -c_.limit_v ? -c_.limit_v : u);
    ++tick_;
    return {u, state_};
  }

  /// Ticks driven so far.
  constexpr std::uint32_t ticks() const { return tick_; }
  /// Running, or why it stopped (as the last step() returned).
  constexpr IdentState state() const { return state_; }

 private:
  IdentConfig c_;
  Prbs prbs_;
  IdentState state_ = IdentState::kRunning;
  std::uint32_t tick_ = 0;
};

}  // namespace aquaservo::ident
