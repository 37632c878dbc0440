// Converter scaling at the HAL boundary. Backends hand over raw ADC and
// DAC codes; these named scalings turn them into metres and volts. The
// same float arithmetic runs on every target, so a given code always maps
// to the same bits.
#pragma once

#include <cstdint>

namespace aquaservo::hal {

/// Position ADC: position_m = offset_m + code * metres_per_count, for
/// min_code <= code <= max_code. Codes outside that range are faults.
struct AdcScale {
  float metres_per_count;  ///< position step of one ADC count
  float offset_m;          ///< position at code 0
  std::int32_t min_code;   ///< lowest valid code (a live zero may lie above 0)
  std::int32_t max_code;   ///< highest valid code

  /// Field-wise equality (exact float compare: a scaling either is the
  /// same bits or it is not); pure, interrupt-safe.
  constexpr bool operator==(const AdcScale&) const = default;
};

/// Valve DAC: code = zero_code + round(volts * counts_per_volt), clamped
/// to [min_code, max_code]. zero_code is the valve's closed centre (0 V).
struct DacScale {
  float counts_per_volt;   ///< DAC counts per valve-card volt
  std::int32_t zero_code;  ///< code for 0 V, the valve's closed centre
  std::int32_t min_code;   ///< lowest code the converter accepts
  std::int32_t max_code;   ///< highest code the converter accepts

  /// Field-wise equality (exact float compare); pure, interrupt-safe.
  constexpr bool operator==(const DacScale&) const = default;
};

/// True when the ADC code lies in the converter's valid range.
constexpr bool code_valid(std::int32_t code, const AdcScale& s) {
  return code >= s.min_code && code <= s.max_code;
}

/// ADC code to metres; interrupt-safe, pure.
constexpr float counts_to_metres(std::int32_t code, const AdcScale& s) {
  return s.offset_m + static_cast<float>(code) * s.metres_per_count;
}

/// Volts to DAC code, rounded half away from zero and clamped; pure.
/// |volts * counts_per_volt| must stay below 2^31 (the scalings do:
/// volts are already saturated to +/-10 V).
constexpr std::int32_t volts_to_counts(float volts, const DacScale& s) {
  const float x = volts * s.counts_per_volt;
  const std::int32_t offset = static_cast<std::int32_t>(x >= 0.0f ? x + 0.5f : x - 0.5f);
  std::int64_t code = static_cast<std::int64_t>(s.zero_code) + offset;
  if (code > s.max_code) code = s.max_code;
  if (code < s.min_code) code = s.min_code;
  return static_cast<std::int32_t>(code);
}

/// DAC code back to volts (what the valve card receives), for simulation
/// and logging. double: the plant side is not firmware. The difference is
/// taken in 64 bits: a code reported by a target may be any int32 (INT32_MIN
/// minus a positive zero code overflows int32); callers still check the
/// code against [min_code, max_code] before applying it.
constexpr double counts_to_volts(std::int32_t code, const DacScale& s) {
  const std::int64_t offset = static_cast<std::int64_t>(code) - s.zero_code;
  return static_cast<double>(offset) / static_cast<double>(s.counts_per_volt);
}

/// Host "ideal" position ADC: 30-bit over the 0.5 m stroke (4.7e-10 m per
/// count), finer than a float can resolve at 0.28 m (3e-8 m), so the
/// controller sees the position to its own precision.
inline constexpr AdcScale kIdealAdc{0.5f / 1073741824.0f, 0.0f, 0, 1073741824};

/// Host "ideal" valve DAC: +/-2^30 codes over +/-10 V (9.3e-9 V per count).
inline constexpr DacScale kIdealDac{1073741824.0f / 10.0f, 0, -1073741824, 1073741824};

}  // namespace aquaservo::hal
