// Excitation generator of the identification experiment: a maximum-length
// pseudo-random binary sequence (PRBS) from an 11-bit Fibonacci LFSR
// (x^11 + x^9 + 1, period 2047 bits), each bit held for a whole number of
// control ticks. Pure, fixed-size, integer state: the same sequence on the
// host and on the target, no libm, no heap.
#pragma once

#include <cstdint>

namespace aquaservo::ident {

/// Period of the sequence in bits (2^11 - 1).
inline constexpr std::uint32_t kPrbsPeriodBits = 2047;

/// PRBS of amplitude +-amplitude_v volts, one step() per control tick.
/// Not interrupt-safe to share: one instance belongs to one loop.
class Prbs {
 public:
  /// bit_ticks >= 1 ticks per bit (1 when given 0); seed selects the phase
  /// (its low 11 bits; 0 maps to 1, the all-zero state is not on the cycle).
  constexpr Prbs(float amplitude_v, std::uint32_t bit_ticks, std::uint32_t seed = 1)
      : amplitude_v_(amplitude_v), bit_ticks_(bit_ticks == 0 ? 1 : bit_ticks),
        state_((seed & 0x7FFu) == 0 ? 1u : (seed & 0x7FFu)) {}

  /// This tick's excitation, volts (+amplitude or -amplitude). O(1).
  constexpr float step() {
    const float v = (state_ & 1u) != 0 ? amplitude_v_ : -amplitude_v_;
    if (++tick_in_bit_ >= bit_ticks_) {
      tick_in_bit_ = 0;
      // Feedback taps 11 and 9 (bits 10 and 8 of the register).
      const std::uint32_t fb = ((state_ >> 10) ^ (state_ >> 8)) & 1u;
      state_ = ((state_ << 1) | fb) & 0x7FFu;
    }
    return v;
  }

  /// The register (1..2047), for tests.
  constexpr std::uint32_t state() const { return state_; }

 private:
  float amplitude_v_;
  std::uint32_t bit_ticks_;
  std::uint32_t state_;
  std::uint32_t tick_in_bit_ = 0;
};

}  // namespace aquaservo::ident
