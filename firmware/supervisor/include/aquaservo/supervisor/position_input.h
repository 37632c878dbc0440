// The loop shell's verdict on one position sample, computed where the
// converter scaling is known and handed to the supervisor. Pure.
#pragma once

#include <cstdint>

#include "aquaservo/supervisor/fault_code.h"

namespace aquaservo::supervisor {

/// Why a sample cannot be used, or kValid.
enum class PositionInput : std::uint8_t {
  kValid = 0,     ///< the code may be converted and used
  kRange,         ///< code outside the converter's [min_code, max_code]
  kLiveZero,      ///< 4-20 mA input below 3.6 mA or above 21 mA (NAMUR NE 43)
  kSsiError,      ///< SSI frame with its error/status bit set
  kRatesInvalid,  ///< measured estimator: rate sensors missing, NaN or beyond bounds
};

/// The fault code a rejected sample raises (kNone for kValid).
constexpr FaultCode fault_code(PositionInput p) {
  switch (p) {
    case PositionInput::kValid: return FaultCode::kNone;
    case PositionInput::kRange: return FaultCode::kPositionRange;
    case PositionInput::kLiveZero: return FaultCode::kPositionLiveZero;
    case PositionInput::kSsiError: return FaultCode::kPositionSsiError;
    case PositionInput::kRatesInvalid: return FaultCode::kRatesInvalid;
  }
  return FaultCode::kPositionRange;
}

/// NAMUR NE 43 window of a 4-20 mA input, as ADC codes. A code below
/// low_code (3.6 mA) or above high_code (21 mA) is a wiring or sensor
/// failure; between the window and the 3.8/20.5 mA saturation band the
/// reading is still a measurement. Both 0: not a current-loop input.
struct LiveZeroWindow {
  std::int32_t low_code = 0;   ///< code of 3.6 mA
  std::int32_t high_code = 0;  ///< code of 21 mA
};

/// Classifies a position code: converter range first, then the NAMUR
/// window, then the SSI error bit. Interrupt-safe.
constexpr PositionInput classify_position(std::int32_t code, std::int32_t min_code,
                                          std::int32_t max_code, const LiveZeroWindow& w,
                                          bool ssi_error) {
  if (code < min_code || code > max_code) return PositionInput::kRange;
  if ((w.low_code != 0 || w.high_code != 0) && (code <= w.low_code || code >= w.high_code))
    return PositionInput::kLiveZero;
  if (ssi_error) return PositionInput::kSsiError;
  return PositionInput::kValid;
}

}  // namespace aquaservo::supervisor
