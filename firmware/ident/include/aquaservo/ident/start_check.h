// The checks an identification experiment's settings pass before a board
// runs it: every field inside the range `aquasim identify-run` accepts,
// the stop window inside the axis's soft limits, the hold position and the
// present position inside the stop window. The first failing check is the
// reason given back over the link. Pure, constexpr, NaN-proof (every test
// is written so that a NaN fails it); no libm.
#pragma once

#include <cstdint>

#include "aquaservo/ident/experiment.h"

namespace aquaservo::ident {

/// Accepted ranges of the settings: the same numbers `aquasim
/// identify-run` checks its flags against (its flag table reads them).
struct IdentRanges {
  static constexpr float kMinAmplitudeV = 0.01f;   ///< PRBS amplitude, volts
  static constexpr float kMaxAmplitudeV = 5.0f;
  static constexpr float kMaxBiasV = 5.0f;         ///< sliding bias, volts (0: none)
  static constexpr std::uint32_t kMinBitTicks = 1;    ///< ticks per PRBS bit
  static constexpr std::uint32_t kMaxBitTicks = 100;
  static constexpr std::uint32_t kMinBiasHalfTicks = 1;  ///< ticks per bias half-period
  static constexpr std::uint32_t kMaxBiasHalfTicks = 60000;
  static constexpr std::uint32_t kMinDurationTicks = 100;    ///< 0.1 s at 1 kHz
  static constexpr std::uint32_t kMaxDurationTicks = 60000;  ///< 60 s at 1 kHz
  static constexpr float kMaxLimitV = 10.0f;       ///< valve saturation: the card's +-10 V
  static constexpr float kMinBiasRatio = 1.0f;     ///< second bias level over the first
  static constexpr float kMaxBiasRatio = 10.0f;
};

/// Why a start was refused (the link's detail byte).
enum class IdentError : std::uint8_t {
  kOk = 0,
  kAmplitude = 1,      ///< amplitude outside [0.01, 5] V
  kBias = 2,           ///< bias outside [0, 5] V
  kBitTicks = 3,       ///< bit length outside [1, 100] ticks
  kBiasHalfTicks = 4,  ///< bias half-period outside [1, 60000] ticks
  kDuration = 5,       ///< duration outside [100, 60000] ticks
  kLimit = 6,          ///< valve limit outside (0, 10] V, or amplitude + the larger bias above it
  kWindow = 7,         ///< stop window not ordered or not inside the soft limits
  kHold = 8,           ///< hold position not strictly inside the stop window
  kPosition = 9,       ///< the present position is not inside the stop window
  kBiasRatio = 10,     ///< second bias level outside [1, 10] x the bias
};

/// The reason as a phrase (for the host's error line). Pure.
constexpr const char* describe(IdentError e) {
  switch (e) {
    case IdentError::kOk: return "ok";
    case IdentError::kAmplitude: return "amplitude outside [0.01, 5] V";
    case IdentError::kBias: return "bias outside [0, 5] V";
    case IdentError::kBitTicks: return "bit length outside [1, 100] ticks";
    case IdentError::kBiasHalfTicks: return "bias half-period outside [1, 60000] ticks";
    case IdentError::kDuration: return "duration outside [100, 60000] ticks (0.1 to 60 s)";
    case IdentError::kLimit: return "valve limit outside (0, 10] V or below amplitude + the larger bias";
    case IdentError::kWindow: return "stop window not inside the board's soft limits";
    case IdentError::kHold: return "hold position not inside the stop window";
    case IdentError::kPosition: return "the axis is not inside the stop window";
    case IdentError::kBiasRatio: return "bias ratio outside [1, 10]";
  }
  return "unknown reason";
}

/// Checks c for a board whose stroke monitor allows [soft_min_m,
/// soft_max_m] and whose axis is now at position_m. Pure, interrupt-safe.
constexpr IdentError check_start(const IdentConfig& c, float soft_min_m, float soft_max_m,
                                 float position_m) {
  using R = IdentRanges;
  if (!(c.amplitude_v >= R::kMinAmplitudeV && c.amplitude_v <= R::kMaxAmplitudeV))
    return IdentError::kAmplitude;
  if (!(c.bias_v >= 0.0f && c.bias_v <= R::kMaxBiasV)) return IdentError::kBias;
  if (!(c.bit_ticks >= R::kMinBitTicks && c.bit_ticks <= R::kMaxBitTicks)) return IdentError::kBitTicks;
  if (!(c.bias_half_ticks >= R::kMinBiasHalfTicks && c.bias_half_ticks <= R::kMaxBiasHalfTicks))
    return IdentError::kBiasHalfTicks;
  if (!(c.duration_ticks >= R::kMinDurationTicks && c.duration_ticks <= R::kMaxDurationTicks))
    return IdentError::kDuration;
  if (!(c.bias_level_ratio >= R::kMinBiasRatio && c.bias_level_ratio <= R::kMaxBiasRatio))
    return IdentError::kBiasRatio;
  if (!(c.limit_v > 0.0f && c.limit_v <= R::kMaxLimitV &&
        c.amplitude_v + c.bias_v * c.bias_level_ratio <= c.limit_v))
    return IdentError::kLimit;
  if (!(c.soft_min_m < c.soft_max_m && c.soft_min_m >= soft_min_m && c.soft_max_m <= soft_max_m))
    return IdentError::kWindow;
  if (!(c.hold_m > c.soft_min_m && c.hold_m < c.soft_max_m)) return IdentError::kHold;
  if (!(position_m >= c.soft_min_m && position_m <= c.soft_max_m)) return IdentError::kPosition;
  return IdentError::kOk;
}

// What passes here also passes the experiment's own valid().
static_assert(check_start(IdentConfig{}, 0.0f, 0.5f, 0.25f) == IdentError::kOk && valid(IdentConfig{}));

}  // namespace aquaservo::ident
