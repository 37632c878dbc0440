// Fixed-point scalar for FPU-less cores: the step's T without a float op.
//
// Fixed<F> is a signed 64-bit two's-complement integer read as raw / 2^F
// (Q(63-F).F). Its arithmetic is stated once, here:
//  * + and -: exact, then saturated.
//  * *: the exact 128-bit product of the raw values, rounded to F fraction
//    bits to nearest with ties away from zero (on the magnitude, so
//    (-a) * b == -(a * b) bit for bit), then saturated.
//  * saturation: every result is clamped to [-kMaxRaw, kMaxRaw]
//    (kMaxRaw = 2^63 - 1; the symmetric range keeps negation exact), never
//    wrapped. The formats (fixed_format.h) leave headroom so that a healthy
//    loop never reaches it: saturation is the proof of no wrap, not a mode.
// There is no division: the step has none (gains are precomputed).
// Conversion from double (design constants, configure time) rounds the
// same way; to_double() is for host reports only, never in a tick.
#pragma once

#include <bit>
#include <cstdint>

#include "aquaservo/core/scalar.h"

namespace aquaservo::core {

/// Largest raw magnitude of every Fixed<F>: results clamp to +-this.
inline constexpr std::int64_t kFixedMaxRaw = INT64_MAX;

/// Saturating sum of two raw values (exact when it fits).
constexpr std::int64_t fixed_add_raw(std::int64_t a, std::int64_t b) {
  // Two's-complement sum computed unsigned (no signed-overflow UB); it
  // overflowed iff both operands share a sign the sum does not.
  const std::int64_t s = static_cast<std::int64_t>(static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(b));
  if (a >= 0 && b >= 0 && s < 0) return kFixedMaxRaw;
  if (a < 0 && b < 0 && s >= 0) return -kFixedMaxRaw;
  return s < -kFixedMaxRaw ? -kFixedMaxRaw : s;
}

/// Saturating negation (exact on the symmetric range).
constexpr std::int64_t fixed_neg_raw(std::int64_t a) { return a < -kFixedMaxRaw ? kFixedMaxRaw : -a; }

/// a x b exactly, from four 16 x 16 -> 32 products: a core without a
/// 32 x 32 -> 64 multiply (ARMv6-M: MULS only) would otherwise call a
/// 64 x 64 library multiply for each of fixed_mul_raw()'s four products.
constexpr std::uint64_t fixed_mul_32x32(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t a0 = a & 0xffffu, a1 = a >> 16, b0 = b & 0xffffu, b1 = b >> 16;
  const std::uint64_t mid = static_cast<std::uint64_t>(a0 * b1) + (a1 * b0);  // < 2^33
  return (static_cast<std::uint64_t>(a1 * b1) << 32) + (mid << 16) + (a0 * b0);
}

/// Product of raw values a and b rounded to f fraction bits (0 < f < 64):
/// round(a b / 2^f), ties away from zero, saturated. Exact 128-bit
/// intermediate from four 32 x 32 -> 64 products, no __int128 (which
/// 32-bit targets lack).
constexpr std::int64_t fixed_mul_raw(std::int64_t a, std::int64_t b, int f) {
  const bool negative = (a < 0) != (b < 0);
  const std::uint64_t ma = a < 0 ? 0u - static_cast<std::uint64_t>(a) : static_cast<std::uint64_t>(a);
  const std::uint64_t mb = b < 0 ? 0u - static_cast<std::uint64_t>(b) : static_cast<std::uint64_t>(b);
  const auto a0 = static_cast<std::uint32_t>(ma), a1 = static_cast<std::uint32_t>(ma >> 32);
  const auto b0 = static_cast<std::uint32_t>(mb), b1 = static_cast<std::uint32_t>(mb >> 32);
  const std::uint64_t p00 = fixed_mul_32x32(a0, b0), p01 = fixed_mul_32x32(a0, b1);
  const std::uint64_t p10 = fixed_mul_32x32(a1, b0), p11 = fixed_mul_32x32(a1, b1);
  // (hi, lo) = p11 2^64 + (p01 + p10) 2^32 + p00, carries tracked by hand.
  const std::uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
  std::uint64_t lo = (p00 & 0xffffffffu) | (mid << 32);
  std::uint64_t hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
  // Round half away from zero: add 2^(f-1) to the magnitude, then shift.
  const std::uint64_t half = std::uint64_t{1} << (f - 1);
  const std::uint64_t lo_r = lo + half;
  if (lo_r < lo) ++hi;
  lo = lo_r;
  const std::uint64_t q_hi = hi >> f;                        // bits 64+ of the quotient
  const std::uint64_t q = (lo >> f) | (hi << (64 - f));      // low 64 bits of the quotient
  if (q_hi != 0 || q > static_cast<std::uint64_t>(kFixedMaxRaw)) return negative ? -kFixedMaxRaw : kFixedMaxRaw;
  const std::int64_t m = static_cast<std::int64_t>(q);
  return negative ? -m : m;
}

/// x 2^f rounded to the nearest integer, ties away from zero, saturated;
/// NaN gives 0. Configure time (double).
constexpr std::int64_t fixed_raw_from_double(double x, int f) {
  if (!(x == x)) return 0;
  double v = x;
  // Exact (a power of two; an overflow is inf, saturated below): one
  // multiply, not f doublings, which on an FPU-less core are f soft-double
  // calls (~4 000 instructions for f = 41 on the Cortex-M0).
  v *= static_cast<double>(std::uint64_t{1} << f);
  const double limit = 9223372036854775807.0;  // 2^63 as a double
  if (v >= limit) return kFixedMaxRaw;
  if (v <= -limit) return -kFixedMaxRaw;
  const double mag = v < 0.0 ? -v : v;
  // From 2^52 on every double is an integer, and adding 0.5 could round
  // to even: truncate instead.
  const double rounded = mag >= 4503599627370496.0 ? mag : mag + 0.5;
  const std::int64_t m = static_cast<std::int64_t>(rounded);
  return v < 0.0 ? -m : m;
}

/// The IEEE-754 binary32 value with bits b as raw / 2^f (0 < f < 63):
/// integer operations only (a float arriving from a float interface, on a
/// core with no FPU). Exact when it fits; finer bits rounded half away
/// from zero like fixed_raw_from_double(); saturated; NaN gives 0.
constexpr std::int64_t fixed_raw_from_float_bits(std::uint32_t b, int f) {
  const bool negative = (b >> 31) != 0;
  const int exp = static_cast<int>((b >> 23) & 0xffu);
  const std::uint32_t frac = b & 0x7fffffu;
  if (exp == 0xff) return frac != 0 ? 0 : (negative ? -kFixedMaxRaw : kFixedMaxRaw);
  // value = m 2^e with m < 2^24; raw = m 2^(e + f).
  const std::uint64_t m = exp == 0 ? frac : (frac | 0x800000u);
  const int shift = (exp == 0 ? -149 : exp - 150) + f;
  std::uint64_t mag = 0;
  if (shift >= 0) {
    if (m != 0 && shift > 63 - 24) {  // m 2^shift may pass 2^63: check exactly
      if (shift >= 63 || (m >> (63 - shift)) != 0) return negative ? -kFixedMaxRaw : kFixedMaxRaw;
    }
    mag = m << shift;
  } else if (-shift < 40) {
    mag = (m + (std::uint64_t{1} << (-shift - 1))) >> -shift;
  }
  const std::int64_t r = static_cast<std::int64_t>(mag > static_cast<std::uint64_t>(kFixedMaxRaw) ? kFixedMaxRaw : mag);
  return negative ? -r : r;
}

/// Bits of the binary32 nearest raw / 2^f (ties to even, as a float
/// conversion rounds): integer operations only.
constexpr std::uint32_t fixed_raw_to_float_bits(std::int64_t raw, int f) {
  const std::uint32_t sign = raw < 0 ? 0x80000000u : 0u;
  std::uint64_t mag = raw < 0 ? 0u - static_cast<std::uint64_t>(raw) : static_cast<std::uint64_t>(raw);
  if (mag == 0) return sign;
  int n = 64 - std::countl_zero(mag);  // bit length, 1..64
  std::uint64_t m = 0;
  if (n > 24) {
    const int sh = n - 24;
    m = mag >> sh;
    const std::uint64_t rem = mag & ((std::uint64_t{1} << sh) - 1u), half = std::uint64_t{1} << (sh - 1);
    if (rem > half || (rem == half && (m & 1u) != 0)) ++m;
    if (m == (std::uint64_t{1} << 24)) {
      m >>= 1;
      ++n;
    }
  } else {
    m = mag << (24 - n);
  }
  // value = m 2^(n - 24 - f), m in [2^23, 2^24): exponent n - 1 - f, always
  // normal for 0 < f < 63 and a 64-bit raw.
  const auto biased = static_cast<std::uint32_t>(n - 1 - f + 127);
  return sign | (biased << 23) | (static_cast<std::uint32_t>(m) & 0x7fffffu);
}

/// Signed Q(63-F).F fixed-point value; see the file comment for the
/// arithmetic. A plain 8-byte aggregate-like value: safe to copy from an
/// interrupt, no heap, no float op in any operator.
template <int F>
class Fixed {
  static_assert(F > 0 && F < 63, "Fixed<F>: 1..62 fraction bits");

 public:
  /// Fraction bits of the format.
  static constexpr int kFractionBits = F;
  /// Integer bits (sign excluded): the range is +-2^kIntegerBits.
  static constexpr int kIntegerBits = 63 - F;

  /// Zero.
  constexpr Fixed() = default;
  /// The integer n (saturated), e.g. T(0), T(1) in generic code.
  constexpr explicit Fixed(int n) : raw_(shift_int(n)) {}
  /// Nearest value to design constant x (configure time: a double op).
  constexpr explicit Fixed(double x) : raw_(fixed_raw_from_double(x, F)) {}

  /// The value with raw integer r (r / 2^F); r = -2^63 saturates.
  static constexpr Fixed from_raw(std::int64_t r) {
    Fixed v;
    v.raw_ = r < -kFixedMaxRaw ? -kFixedMaxRaw : r;
    return v;
  }
  /// The float x exactly when it fits (integer operations only: a
  /// float-interface value reaching the tick of an FPU-less core).
  static constexpr Fixed from_float(float x) { return from_raw(fixed_raw_from_float_bits(std::bit_cast<std::uint32_t>(x), F)); }
  /// The nearest float, ties to even (integer operations only).
  constexpr float to_float() const { return std::bit_cast<float>(fixed_raw_to_float_bits(raw_, F)); }
  /// The raw integer, value x 2^F.
  constexpr std::int64_t raw() const { return raw_; }
  /// The value as a double: host reports and tests only, never in a tick.
  constexpr double to_double() const {
    double v = static_cast<double>(raw_);
    // Exact: 2^-F is a double and the product stays normal (|raw| >= 1);
    // one multiply instead of F halvings, the same bits.
    v *= 1.0 / static_cast<double>(std::uint64_t{1} << F);
    return v;
  }
  /// This times the integer n (|n| < 2^62), exact then saturated: a
  /// converter code times its scaling, where the code itself may lie far
  /// outside the format's integer range.
  constexpr Fixed times(std::int64_t n) const { return from_raw(fixed_mul_raw(raw_, 2 * n, 1)); }
  /// The integer nearest value x 2^s (0 <= s < F), ties away from zero:
  /// a DAC code from volts times a counts-per-volt scaling stored / 2^s.
  constexpr std::int64_t round_scaled(int s) const {
    const int shift = F - s;
    const std::uint64_t mag = raw_ < 0 ? 0u - static_cast<std::uint64_t>(raw_) : static_cast<std::uint64_t>(raw_);
    const std::int64_t q = static_cast<std::int64_t>((mag + (std::uint64_t{1} << (shift - 1))) >> shift);
    return raw_ < 0 ? -q : q;
  }
  /// The largest representable value, 2^(63-F) - 2^-F.
  static constexpr Fixed max() { return from_raw(kFixedMaxRaw); }

  friend constexpr Fixed operator+(Fixed a, Fixed b) { return from_raw(fixed_add_raw(a.raw_, b.raw_)); }
  friend constexpr Fixed operator-(Fixed a, Fixed b) { return from_raw(fixed_add_raw(a.raw_, fixed_neg_raw(b.raw_))); }
  friend constexpr Fixed operator-(Fixed a) { return from_raw(fixed_neg_raw(a.raw_)); }
  friend constexpr Fixed operator*(Fixed a, Fixed b) { return from_raw(fixed_mul_raw(a.raw_, b.raw_, F)); }
  /// Accumulates in place (saturating), as generic code's x += y.
  constexpr Fixed& operator+=(Fixed b) { return *this = *this + b; }
  constexpr Fixed& operator-=(Fixed b) { return *this = *this - b; }
  friend constexpr bool operator==(Fixed a, Fixed b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Fixed a, Fixed b) { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Fixed a, Fixed b) { return a.raw_ < b.raw_; }
  friend constexpr bool operator<=(Fixed a, Fixed b) { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>(Fixed a, Fixed b) { return a.raw_ > b.raw_; }
  friend constexpr bool operator>=(Fixed a, Fixed b) { return a.raw_ >= b.raw_; }

 private:
  static constexpr std::int64_t shift_int(int n) {
    const std::int64_t lim = kFixedMaxRaw >> F;  // largest integer that fits
    if (n > lim) return kFixedMaxRaw;
    if (n < -lim) return -kFixedMaxRaw;
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(static_cast<std::int64_t>(n)) << F);
  }

  std::int64_t raw_ = 0;
};

/// Design constants reach a Fixed<F> step by the rounding above.
template <int F>
struct ScalarTraits<Fixed<F>> {
  /// Nearest Fixed<F> to x, ties away from zero (configure time).
  static constexpr Fixed<F> from_double(double x) { return Fixed<F>(x); }
  /// The value as a double (host reports only).
  static constexpr double to_double(Fixed<F> x) { return x.to_double(); }
  /// A float-interface value, exactly, in integer operations.
  static constexpr Fixed<F> from_float(float x) { return Fixed<F>::from_float(x); }
  /// The nearest float, in integer operations.
  static constexpr float to_float(Fixed<F> x) { return x.to_float(); }
};

}  // namespace aquaservo::core
