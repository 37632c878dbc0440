// Velocity, acceleration and jerk limits of a profiled move, their
// defaults derived from the plant, and their validation.
//
// Defaults (docs/design.md, "Motion profiles"), with U = 10 V the card's
// range and the nominal model Kqa = 0.01 m/s/V, wn = 180 rad/s:
//   velocity  0.9 Kqa U        = 0.09 m/s   (90 % of full-opening speed)
//   accel     0.5 Kqa U wn     = 9 m/s^2    (half the acceleration scale
//                                            of the water column)
//   jerk      0.5 Kqa U wn^2   = 1620 m/s^3 (half the jerk a full valve
//                                            step gives at rest)
// In units of U the model-inverse feedforward along a rest-to-rest S-curve
// (core/feedforward.h) is v/(Kqa U) + 2 delta a/(Kqa U wn) + j/(Kqa U wn^2):
// 0.25 + 0.10 + 0.50 = 0.85 at the end of the first jerk phase and 0.9 at
// cruise, its peak; so the nominal move never saturates the valve and at
// least 1 V stays for the feedback.
//
// Behind a valve with dynamics (a second-order spool, valve_model.h) the
// velocity uses 0.63 Kqa U instead (0.7 of the ideal valve's): measured on
// the data-sheet family (docs/design.md, "The family's runs"), the
// overshoot of a short profiled move on the nonlinear plant grows with the
// cruise speed, not with the acceleration or jerk (halving those changed
// it by < 0.3 points; 0.7x the speed took the worst from 1.44 % to 0.98 %),
// so the spool's and the column's lag at the end of the cruise is what the
// feedforward leaves; the slower cruise keeps every member inside the
// issue's 1 % and 1.3x. Acceleration and jerk stay as above. The ideal
// valve (the paper's plant) keeps exactly the limits above.
#pragma once

#include "aquaservo/core/config.h"
#include "aquaservo/core/model.h"
#include "aquaservo/core/valve_model.h"

namespace aquaservo::motion {

/// Limits of one move; all strictly positive. SI units.
struct Limits {
  float velocity_mps;  ///< |v| bound
  float accel_mps2;    ///< |a| bound
  float jerk_mps3;     ///< |j| bound
};

/// Fraction of the full-opening speed Kqa U the default velocity uses.
inline constexpr double kVelocityFraction = 0.9;
/// Fraction of Kqa U the default velocity uses behind a valve with
/// dynamics (0.7 kVelocityFraction, measured: see the file comment).
inline constexpr double kVelocityFractionValve = 0.63;
/// Fraction of the column's acceleration scale Kqa U wn the default uses.
inline constexpr double kAccelFraction = 0.5;
/// Fraction of the full-step jerk Kqa U wn^2 the default uses.
inline constexpr double kJerkFraction = 0.5;

/// Default limits of plant p behind a +/- limit_v valve card and valve v
/// (ideal by default) (configure time, double arithmetic, constexpr).
constexpr Limits default_limits(const core::PlantParams& p = core::kNominalPlant,
                                double limit_v = core::kSupplyLimitV, const core::ValveParams& v = {}) {
  const double speed = p.kqa_mps_per_v * limit_v;  // full-opening speed
  const double velocity_fraction = v.dynamic() ? kVelocityFractionValve : kVelocityFraction;
  return {static_cast<float>(velocity_fraction * speed),
          static_cast<float>(kAccelFraction * speed * p.wn_rad_s),
          static_cast<float>(kJerkFraction * speed * p.wn_rad_s * p.wn_rad_s)};
}

/// Accepted ranges: shared by the CLI's messages and the link's move-to
/// command (firmware never plans with a value it did not check).
struct LimitRanges {
  static constexpr float kMinVelocityMps = 1e-3f;  ///< slower moves: use a setpoint
  static constexpr float kMaxVelocityMps = 0.5f;   ///< 5x the full-opening speed
  static constexpr float kMinAccelMps2 = 1e-2f;
  static constexpr float kMaxAccelMps2 = 1000.0f;  ///< 6x beyond the column's scale
  static constexpr float kMinJerkMps3 = 1.0f;
  static constexpr float kMaxJerkMps3 = 1e6f;
};

/// True when every limit is inside LimitRanges (false for NaN). Pure,
/// interrupt-safe.
constexpr bool valid(const Limits& l) {
  using R = LimitRanges;
  return core::in_range(l.velocity_mps, R::kMinVelocityMps, R::kMaxVelocityMps) &&
         core::in_range(l.accel_mps2, R::kMinAccelMps2, R::kMaxAccelMps2) &&
         core::in_range(l.jerk_mps3, R::kMinJerkMps3, R::kMaxJerkMps3);
}

}  // namespace aquaservo::motion
