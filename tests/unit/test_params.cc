// The parameter set's field table and its one validation (validate.h):
// every field's range error, choices, signs, NaN, cross-field rules.
#include <cmath>
#include <cstdio>
#include <limits>

#include "aquaservo/params/axis.h"
#include "aquaservo/params/validate.h"
#include "check.h"

using namespace aquaservo::params;

namespace {

// Every field refuses a value just outside each end of its range, NaN and
// infinity, and accepts both ends; the error names that field.
void test_every_field_range() {
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const Field& f = kFields[i];
    const auto refused = [&](double v, ParamCode want) {
      ParamSet p = kDefaults;
      set(p, f, v);
      const ParamError e = validate(p);
      if (e.code != want || e.field != i) {
        std::fprintf(stderr, "field %s value %g: code %d field %d\n", f.key, v,
                     static_cast<int>(e.code), e.field);
        CHECK(false);
      }
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    CHECK(check_field(i, nan).code == ParamCode::kNotANumber && check_field(i, nan).field == i);
    CHECK(check_field(i, inf).code == ParamCode::kNotANumber);
    CHECK(check_field(i, -inf).code == ParamCode::kNotANumber);
    if (f.kind != Kind::kChoice) refused(nan, ParamCode::kNotANumber);
    switch (f.kind) {
      case Kind::kReal: {
        const double step = (f.max - f.min) * 1e-9 + 1e-300;
        refused(f.min - std::fabs(f.min) * 1e-12 - step, ParamCode::kOutOfRange);
        refused(f.max + std::fabs(f.max) * 1e-12 + step, ParamCode::kOutOfRange);
        CHECK(check_value(f, f.min) == ParamCode::kOk);
        CHECK(check_value(f, f.max) == ParamCode::kOk);
        break;
      }
      case Kind::kChoice:
        refused(static_cast<double>(f.choices.count), ParamCode::kNotAChoice);
        refused(-1.0, ParamCode::kNotAChoice);  // stored as 255
        refused(0.5, ParamCode::kNotAChoice);
        CHECK(check_value(f, 0.5) == ParamCode::kNotAChoice);
        CHECK(check_value(f, -1.0) == ParamCode::kNotAChoice);
        for (std::uint8_t c = 0; c < f.choices.count; ++c)
          CHECK(check_value(f, c) == ParamCode::kOk);
        break;
      case Kind::kSign:
        refused(0.0, ParamCode::kNotASign);
        refused(0.999, ParamCode::kNotASign);
        CHECK(check_value(f, -1.0) == ParamCode::kOk);
        CHECK(check_value(f, 1.0) == ParamCode::kOk);
        break;
    }
    // The default lies inside the range.
    CHECK(check_value(f, get(kDefaults, f)) == ParamCode::kOk);
  }
}

// The three pinned keys exist with the paper's values as defaults.
void test_pinned_keys() {
  const std::size_t kqa = find_field("plant.kqa_m_per_s_per_v");
  const std::size_t wn = find_field("plant.wn_rad_s");
  const std::size_t d = find_field("plant.damping");
  CHECK(kqa < kFieldCount && wn < kFieldCount && d < kFieldCount);
  CHECK(get(kDefaults, kFields[kqa]) == 0.01);
  CHECK(get(kDefaults, kFields[wn]) == 180.0);
  CHECK(get(kDefaults, kFields[d]) == 0.1);
  CHECK(find_field("plant.nope") == kFieldCount);
  CHECK(check_field(kFieldCount, 0.0).code == ParamCode::kUnknownField);
}

// Stroke and soft limits must be ordered.
void test_cross_field() {
  ParamSet p = kDefaults;
  p.stroke_min_m = 0.5;
  p.stroke_max_m = 0.5;
  CHECK(validate(p).code == ParamCode::kStrokeOrder);
  p = kDefaults;
  p.soft_min_m = -0.01;  // below the stroke
  CHECK(validate(p).code == ParamCode::kSoftLimits);
  p = kDefaults;
  p.soft_max_m = 0.51;  // above the stroke
  CHECK(validate(p).code == ParamCode::kSoftLimits);
  p = kDefaults;
  p.soft_min_m = 0.3;
  p.soft_max_m = 0.3;  // empty
  CHECK(validate(p).code == ParamCode::kSoftLimits);
  p = kDefaults;
  p.soft_min_m = 0.1;
  p.soft_max_m = 0.4;
  CHECK(validate(p).ok());
}

}  // namespace

// The direction compensation: with the plant's gains 2r/(1+r) Kqa
// extending and 2/(1+r) Kqa retracting, the scaled command meets Kqa both
// ways; r = 1 multiplies by exactly 1 (no bit of a default run changes).
void test_direction_compensation() {
  ParamSet p{};
  const Applied one = apply(p);
  CHECK(one.axis.valve_extend_scale == 1.0f && one.axis.valve_retract_scale == 1.0f);
  for (double r : {0.5, 0.8, 1.207, 2.0}) {
    p.valve_extend_retract_ratio = r;
    const Applied a = apply(p);
    CHECK(a.check.ok());
    CHECK_REL(a.axis.valve_extend_scale * 2.0 * r / (1.0 + r), 1.0, 1e-6);
    CHECK_REL(a.axis.valve_retract_scale * 2.0 / (1.0 + r), 1.0, 1e-6);
  }
  p.valve_extend_retract_ratio = 2.5;  // outside [0.5, 2]
  CHECK(!validate(p).ok());
}

int main() {
  test_direction_compensation();
  test_every_field_range();
  test_pinned_keys();
  test_cross_field();
  return aquaservo::test::finish("test_params");
}
