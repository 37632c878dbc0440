// core::Fixed against exact rational arithmetic: every raw result is
// compared with the exact 128-bit product or sum, rounded and clamped as
// fixed.h states (round half away from zero, saturate to +-(2^63 - 1)).
#include <cstdint>

#include "aquaservo/core/fixed.h"
#include "check.h"

using namespace aquaservo;
using core::Fixed;
// GCC/Clang's 128-bit integers (host test only; __extension__ for -pedantic).
__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

namespace {

constexpr std::int64_t kMax = INT64_MAX;

// The exact reference: round(p / 2^f) half away from zero, then clamp.
std::int64_t exact_round_clamp(i128 p, int f) {
  const bool neg = p < 0;
  const u128 mag = neg ? static_cast<u128>(-p) : static_cast<u128>(p);
  const u128 q = (mag + (static_cast<u128>(1) << (f - 1))) >> f;
  if (q > static_cast<u128>(kMax)) return neg ? -kMax : kMax;
  return neg ? -static_cast<std::int64_t>(q) : static_cast<std::int64_t>(q);
}

// Seeded 64-bit LCG (Knuth's MMIX constants): reproducible operands.
struct Lcg {
  std::uint64_t s;
  std::uint64_t next() { return s = s * 6364136223846793005ull + 1442695040888963407ull; }
  // A signed value of about `bits` significant bits, sign random.
  std::int64_t operand(int bits) {
    const std::uint64_t r = next();
    const std::int64_t m = static_cast<std::int64_t>(r >> (64 - bits));
    return (next() >> 63) != 0u ? -m : m;
  }
};

// Multiply: 200 000 random pairs over every magnitude class and several
// formats, each bit-identical to the exact rounded product.
void test_multiply_exact() {
  Lcg g{20261222};
  int mismatches = 0;
  const int formats[] = {1, 20, 31, 42, 62};
  for (int f : formats)
    for (int i = 0; i < 40000; ++i) {
      const std::int64_t a = g.operand(1 + static_cast<int>(g.next() % 63));
      const std::int64_t b = g.operand(1 + static_cast<int>(g.next() % 63));
      const std::int64_t got = core::fixed_mul_raw(a, b, f);
      if (got != exact_round_clamp(static_cast<i128>(a) * b, f)) ++mismatches;
      // Sign symmetry of the rounding: (-a) b = -(a b) exactly.
      if (core::fixed_mul_raw(-a, b, f) != -got) ++mismatches;
    }
  CHECK(mismatches == 0);
}

// Rounding mode on exact ties and just either side of them.
void test_rounding_mode() {
  using Q1 = Fixed<1>;
  // Raw products over 2^f: exact ties go away from zero, not to even.
  CHECK(core::fixed_mul_raw(1, 1, 2) == 0);    // 0.25 -> 0
  CHECK(core::fixed_mul_raw(1, 1, 1) == 1);    // 0.5 -> 1
  CHECK(core::fixed_mul_raw(-1, 1, 1) == -1);  // -0.5 -> -1
  CHECK(core::fixed_mul_raw(3, 1, 1) == 2);    // 1.5 -> 2
  CHECK(core::fixed_mul_raw(5, 1, 1) == 3);    // 2.5 -> 3 (not to even)
  CHECK(core::fixed_mul_raw(-5, 1, 1) == -3);
  CHECK(core::fixed_mul_raw(3, 1, 2) == 1);    // 0.75 -> 1
  CHECK(core::fixed_mul_raw(5, 1, 3) == 1);    // 0.625 -> 1
  CHECK(core::fixed_mul_raw(3, 1, 3) == 0);    // 0.375 -> 0
  // 1.5 x 1.5 = 2.25 in Q.1: raw 3 x 3 = 9 / 2 = 4.5 -> raw 5 (2.5).
  CHECK((Q1(1.5) * Q1(1.5)).raw() == 5);
  // From double: the same rule.
  CHECK(Q1(0.25).raw() == 1);
  CHECK(Q1(-0.25).raw() == -1);
  CHECK(Q1(0.2499).raw() == 0);
  CHECK(Fixed<42>(0.1).raw() == 439804651110);  // 0.1 x 2^42 = 439804651110.4
  CHECK(Fixed<42>(-0.1).raw() == -439804651110);
  // Beyond 2^52 the scaled double is already an integer: no +0.5 rounding.
  // (2^52 + 1) + 0.5 would round to 2^52 + 2 in double.
  CHECK(Fixed<10>(4503599627370497.0 / 1024.0).raw() == 4503599627370497);
}

// Saturation: every operation clamps to +-(2^63 - 1) and never wraps.
void test_saturate() {
  using Q = Fixed<42>;
  const Q top = Q::max();
  const Q one = Q(1);
  CHECK((top + one).raw() == kMax);
  CHECK((-top - one).raw() == -kMax);
  CHECK((top - (-top)).raw() == kMax);
  CHECK(Q::from_raw(INT64_MIN).raw() == -kMax);
  CHECK((-Q::from_raw(INT64_MIN)).raw() == kMax);
  CHECK((top * Q(2)).raw() == kMax);
  CHECK((top * Q(-2)).raw() == -kMax);
  CHECK(Q(1e300).raw() == kMax);
  CHECK(Q(-1e300).raw() == -kMax);
  CHECK(Q(3000000).raw() == kMax);   // > 2^21, the Q21.42 range
  CHECK(Q(-3000000).raw() == -kMax);
  CHECK(Q(__builtin_nan("")).raw() == 0);
  // Just inside: (2^21 - 2^-42) x 1 is exact.
  CHECK((top * one).raw() == kMax);
  // An add that fits is exact even next to the rail.
  CHECK((Q::from_raw(kMax - 5) + Q::from_raw(5)).raw() == kMax);
  CHECK((Q::from_raw(kMax - 5) + Q::from_raw(4)).raw() == kMax - 1);
  // Random sums against the exact 128-bit sum, clamped.
  Lcg g{77};
  int mismatches = 0;
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t a = g.operand(63), b = g.operand(63);
    const i128 s = static_cast<i128>(a) + b;
    const std::int64_t want = s > kMax ? kMax : (s < -kMax ? -kMax : static_cast<std::int64_t>(s));
    if (core::fixed_add_raw(a, b) != want) ++mismatches;
  }
  CHECK(mismatches == 0);
}

// Accumulate: a 3-term dot product as the step forms it (K xh) equals the
// sum of the exactly rounded products, and lies within 3/2 ulp of the exact
// rational sum.
void test_accumulate() {
  using Q = Fixed<42>;
  Lcg g{5};
  int mismatches = 0;
  int beyond_bound = 0;
  for (int i = 0; i < 50000; ++i) {
    std::int64_t k[3], x[3];
    for (int j = 0; j < 3; ++j) {
      k[j] = g.operand(55);  // |k| < 2^13 in Q21.42
      x[j] = g.operand(48);  // |x| < 2^6: the sum fits 2^21
    }
    const Q acc = Q::from_raw(k[0]) * Q::from_raw(x[0]) + Q::from_raw(k[1]) * Q::from_raw(x[1]) +
                  Q::from_raw(k[2]) * Q::from_raw(x[2]);
    i128 sum_rounded = 0, sum_exact = 0;
    for (int j = 0; j < 3; ++j) {
      sum_rounded += exact_round_clamp(static_cast<i128>(k[j]) * x[j], 42);
      sum_exact += static_cast<i128>(k[j]) * x[j];
    }
    if (acc.raw() != static_cast<std::int64_t>(sum_rounded)) ++mismatches;
    // |acc 2^42 - exact| <= 3 x 2^41 (each product off by at most half an ulp).
    const i128 err = static_cast<i128>(acc.raw()) * (static_cast<i128>(1) << 42) - sum_exact;
    const i128 bound = static_cast<i128>(3) << 83;
    if (err > bound || err < -bound) ++beyond_bound;
  }
  CHECK(mismatches == 0);
  CHECK(beyond_bound == 0);
}

// Integers, comparisons and the report conversion.
void test_values() {
  using Q = Fixed<42>;
  CHECK(Q(3).raw() == (std::int64_t{3} << 42));
  CHECK(Q(-3).raw() == -(std::int64_t{3} << 42));
  CHECK(Q(0.5) < Q(1) && Q(1) > Q(0.5) && Q(1) >= Q(1) && Q(1) <= Q(1) && Q(1) != Q(0));
  CHECK(Q(0.125).to_double() == 0.125);
  CHECK(Q(-7.25).to_double() == -7.25);
  static_assert(Q::kIntegerBits == 21 && Q::kFractionBits == 42);
  static_assert((Q(2) * Q(0.25)).raw() == Q(0.5).raw(), "constexpr arithmetic");
}

// Float interface conversions in integer operations: from a float exactly
// as from its double (every float is a double), to the float nearest (as
// the double-to-float conversion of the exact value, which the value's 64
// bits hold exactly in a double only up to 2^53: checked on values that do
// and on a random set against a long double reference).
void test_float_conversions() {
  using Q = Fixed<41>;
  Lcg g{99};
  int from_mismatch = 0, to_mismatch = 0;
  for (int i = 0; i < 200000; ++i) {
    const auto bits = static_cast<std::uint32_t>(g.next() >> 32);
    float x = 0;
    __builtin_memcpy(&x, &bits, 4);
    if (x != x) continue;  // NaN: 0 by both (checked below)
    if (Q::from_float(x).raw() != Q(static_cast<double>(x)).raw()) ++from_mismatch;
    const Q v = Q::from_raw(g.operand(1 + static_cast<int>(g.next() % 63)));
    const float want = static_cast<float>(static_cast<long double>(v.raw()) / static_cast<long double>(1ull << 41));
    if (v.to_float() != want) ++to_mismatch;
  }
  CHECK(from_mismatch == 0);
  CHECK(to_mismatch == 0);
  CHECK(Q::from_float(__builtin_nanf("")).raw() == 0);
  CHECK(Q::from_float(__builtin_inff()).raw() == kMax);
  CHECK(Q::from_float(-__builtin_inff()).raw() == -kMax);
  CHECK(Q::from_float(1e-30f).raw() == 0);
  CHECK(Q::from_float(0.28f).to_float() == 0.28f);  // a float survives the round trip
  CHECK(Q(0.0).to_float() == 0.0f);
}

}  // namespace

int main() {
  test_multiply_exact();
  test_rounding_mode();
  test_saturate();
  test_accumulate();
  test_values();
  test_float_conversions();
  return test::finish("test_fixed");
}
