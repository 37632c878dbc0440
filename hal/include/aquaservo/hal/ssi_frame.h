// SSI (synchronous serial interface) frames of an absolute position
// transducer, as the board's SPI receives them: pure encoding and decoding,
// shared by the STM32F4 backend, the simulator's transducer model and the
// host unit tests.
//
// The master clocks word_bits bits, MSB first. Layout of the received word:
//   bit 31                      latch bit: the first clock edge freezes the
//                               position; its data value is not defined
//   next frame_bits - 1 bits    position count, Gray or binary, MSB first
//   next bit                    error bit (1: the transducer reports a fault,
//                               e.g. magnet lost or outside its measuring length)
//   remaining bits              0: after the frame the transducer holds its
//                               data line low until the monoflop time expires
// A word whose trailing bits are not 0 (data line stuck high, wrong frame
// length, clock too fast for the cable) does not decode.
#pragma once

#include <cstdint>

#include "aquaservo/hal/converters.h"

namespace aquaservo::hal {

/// SSI frame format; chosen at build time on the board, per run in the simulator.
struct SsiFormat {
  int frame_bits;  ///< 24..26: position bits plus the error bit
  bool gray;       ///< true: position in reflected binary (Gray) code
};

/// Bits the SPI clocks per frame: two 16-bit SPI words.
inline constexpr int kSsiWordBits = 32;

/// True for a format the codec supports (24..26 bit frames).
constexpr bool valid(const SsiFormat& f) { return f.frame_bits >= 24 && f.frame_bits <= 26; }

/// Reflected binary code of b; pure.
constexpr std::uint32_t binary_to_gray(std::uint32_t b) { return b ^ (b >> 1); }

/// Binary value of Gray code g (prefix XOR from the MSB down); pure,
/// interrupt-safe, 5 shift-XOR steps.
constexpr std::uint32_t gray_to_binary(std::uint32_t g) {
  g ^= g >> 16;
  g ^= g >> 8;
  g ^= g >> 4;
  g ^= g >> 2;
  g ^= g >> 1;
  return g;
}

/// Position bits of the format (frame_bits - 1).
constexpr int position_bits(const SsiFormat& f) { return f.frame_bits - 1; }

/// Largest position count the format can carry.
constexpr std::uint32_t max_count(const SsiFormat& f) {
  return (std::uint32_t{1} << position_bits(f)) - 1u;
}

/// The word the SPI receives for a position count (masked to the format's
/// bits) and error flag; the latch bit is sent as 1. Pure (the simulator's
/// transducer and the tests use it).
constexpr std::uint32_t ssi_word(std::uint32_t count, bool error, const SsiFormat& f) {
  const std::uint32_t c = count & max_count(f);
  const std::uint32_t code = f.gray ? binary_to_gray(c) : c;
  const std::uint32_t frame = (code << 1) | (error ? 1u : 0u);
  const int trailing = kSsiWordBits - 1 - f.frame_bits;
  return (1u << 31) | (frame << trailing);
}

/// Marks a position that must not be used: outside every AdcScale's valid
/// range, so the loop's existing range check faults on it.
inline constexpr std::int32_t kInvalidPositionCode = INT32_MIN;

/// Decodes a received word into a position count, or kInvalidPositionCode
/// when the error bit is set or the trailing bits are not 0. Whether the
/// count lies in the stroke is the loop's check (AdcScale min/max). Pure,
/// interrupt-safe, constant time.
constexpr std::int32_t decode_ssi(std::uint32_t word, const SsiFormat& f) {
  const int trailing = kSsiWordBits - 1 - f.frame_bits;
  const std::uint32_t tail_mask = (std::uint32_t{1} << trailing) - 1u;
  if ((word & tail_mask) != 0) return kInvalidPositionCode;
  const std::uint32_t frame = (word >> trailing) & ((std::uint32_t{1} << f.frame_bits) - 1u);
  if ((frame & 1u) != 0) return kInvalidPositionCode;
  const std::uint32_t code = frame >> 1;
  return static_cast<std::int32_t>(f.gray ? gray_to_binary(code) : code);
}

/// Position scaling of an SSI transducer whose count 0 lies zero_offset_m
/// before the stroke's start (the transducer's null zone) with resolution
/// metres_per_count: position = count * res - zero_offset. Valid codes are
/// those inside the stroke [stroke_min_m, stroke_max_m]; count 0 (a data
/// line stuck low) is then outside it. Design time (divides).
constexpr AdcScale ssi_scale(double metres_per_count, double zero_offset_m, double stroke_min_m,
                             double stroke_max_m) {
  // A millionth of a count of slack: 0.025 / 1e-6 is 25000.000000000004 in double.
  const double lo = (stroke_min_m + zero_offset_m) / metres_per_count - 1e-6;
  const double hi = (stroke_max_m + zero_offset_m) / metres_per_count + 1e-6;
  auto ceil_i = [](double x) {
    const auto i = static_cast<std::int32_t>(x);
    return static_cast<double>(i) < x ? i + 1 : i;
  };
  return {static_cast<float>(metres_per_count), static_cast<float>(-zero_offset_m), ceil_i(lo),
          static_cast<std::int32_t>(hi)};
}

}  // namespace aquaservo::hal
