// The one validation of a parameter set, shared by the host (text files,
// command line) and the target (link, flash). Pure, constexpr, no heap, no
// exceptions, no libm.
//
// Two layers: check_value() checks one value against its field's entry in
// kFields (type and range); validate() checks every field and then the
// relations between fields. Whether the design built from a valid set can
// work is the next step, check_design() in design_check.h.
#pragma once

#include <cstddef>
#include <cstdint>

#include "aquaservo/params/field_table.h"
#include "aquaservo/params/param_set.h"

namespace aquaservo::params {

/// Why a value or a set was refused. Values are stable: they travel over
/// the link as a status detail.
enum class ParamCode : std::uint8_t {
  kOk = 0,
  kNotANumber = 1,    ///< NaN or infinite
  kOutOfRange = 2,    ///< real outside [min, max] of its field
  kNotAChoice = 3,    ///< choice index not one of the field's names
  kNotASign = 4,      ///< sign other than -1 or +1
  kStrokeOrder = 5,   ///< stroke.min_m >= stroke.max_m
  kSoftLimits = 6,    ///< soft limits not ordered inside the stroke
  kUnknownField = 7,  ///< field index beyond the table (link)
  kKalmanNoise = 8,   ///< Kalman measurement variance below (1 nm)^2
};

/// Outcome of a check: a code and, for field errors, the field's index.
struct ParamError {
  ParamCode code = ParamCode::kOk;
  std::uint8_t field = 0;  ///< index into kFields of the offending field
  /// True when the value or set was accepted.
  constexpr bool ok() const { return code == ParamCode::kOk; }
};

/// One line describing a code (the field name and range come from kFields).
constexpr const char* describe(ParamCode c) {
  switch (c) {
    case ParamCode::kOk: return "accepted";
    case ParamCode::kNotANumber: return "not a finite number";
    case ParamCode::kOutOfRange: return "outside its accepted range";
    case ParamCode::kNotAChoice: return "not one of the accepted names";
    case ParamCode::kNotASign: return "not -1 or +1";
    case ParamCode::kStrokeOrder: return "stroke.min_m must be below stroke.max_m";
    case ParamCode::kSoftLimits:
      return "need stroke.min_m <= limits.soft_min_m < limits.soft_max_m <= stroke.max_m";
    case ParamCode::kUnknownField: return "no such field";
    case ParamCode::kKalmanNoise:
      return "Kalman gain needs kalman_noise_std_m^2 + kalman_resolution_m^2/12 >= (1 nm)^2";
  }
  return "unknown error";
}

/// True for a finite double (NaN fails every comparison; infinities fail
/// the magnitude bound).
constexpr bool finite(double v) { return v == v && v <= 1.7976931348623157e308 && v >= -1.7976931348623157e308; }

/// Checks value v for field f (a choice value is its index). Pure.
constexpr ParamCode check_value(const Field& f, double v) {
  if (!finite(v)) return ParamCode::kNotANumber;
  if (f.auto_ok && v == kAuto) return ParamCode::kOk;
  switch (f.kind) {
    case Kind::kReal:
      return v >= f.min && v <= f.max ? ParamCode::kOk : ParamCode::kOutOfRange;
    case Kind::kChoice:
      for (std::uint8_t i = 0; i < f.choices.count; ++i)
        if (v == static_cast<double>(i)) return ParamCode::kOk;
      return ParamCode::kNotAChoice;
    case Kind::kSign:
      return v == 1.0 || v == -1.0 ? ParamCode::kOk : ParamCode::kNotASign;
  }
  return ParamCode::kOutOfRange;
}

/// Checks value v for the field with index `field`. Pure.
constexpr ParamError check_field(std::size_t field, double v) {
  if (field >= kFieldCount) return {ParamCode::kUnknownField, 0};
  return {check_value(kFields[field], v), static_cast<std::uint8_t>(field)};
}

/// Checks every field of p, in table order, then the cross-field rules.
/// Returns the first problem. Pure; a few hundred operations.
constexpr ParamError validate(const ParamSet& p) {
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const ParamError e = check_field(i, get(p, kFields[i]));
    if (!e.ok()) return e;
  }
  if (!(p.stroke_min_m < p.stroke_max_m))
    return {ParamCode::kStrokeOrder, static_cast<std::uint8_t>(find_field("stroke.max_m"))};
  if (!(p.stroke_min_m <= p.soft_min_m && p.soft_min_m < p.soft_max_m &&
        p.soft_max_m <= p.stroke_max_m))
    return {ParamCode::kSoftLimits, static_cast<std::uint8_t>(find_field("limits.soft_min_m"))};
  if (p.design_observer_gain == 1 &&
      !(p.design_kalman_noise_std_m * p.design_kalman_noise_std_m +
            p.design_kalman_resolution_m * p.design_kalman_resolution_m / 12.0 >= 1e-18))
    return {ParamCode::kKalmanNoise, static_cast<std::uint8_t>(find_field("design.kalman_noise_std_m"))};
  return {};
}

/// The compiled-in defaults: the paper's actuator and design.
inline constexpr ParamSet kDefaults{};
static_assert(validate(kDefaults).ok(), "the default parameter set must validate");
static_assert(kFieldCount < 256, "field indices travel as one byte");

// Every default in the struct lies in its table range (checked above) and
// every table entry points at a distinct member: a second entry for the
// same member would make one of them silently dead.
constexpr bool members_distinct() {
  for (std::size_t i = 0; i < kFieldCount; ++i)
    for (std::size_t j = i + 1; j < kFieldCount; ++j) {
      if (kFields[i].real != nullptr && kFields[i].real == kFields[j].real) return false;
      if (kFields[i].index != nullptr && kFields[i].index == kFields[j].index) return false;
      if (same_key(kFields[i].key, kFields[j].key)) return false;
    }
  return true;
}
static_assert(members_distinct(), "each field table entry names its own member and key");

}  // namespace aquaservo::params
