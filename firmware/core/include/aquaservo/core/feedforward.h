// The reference state a profiled move hands the controller each tick, and
// the feedforward command from the inverse of the model of eq. (1)-(3).
//
// The model x1' = x2, x2' = x3, x3' = -wn^2 x2 - 2 delta wn x3 + Kqa wn^2 u
// solved for u along a reference (r, v, a, j) gives
//   u_ff = v / Kqa + 2 delta a / (Kqa wn) + j / (Kqa wn^2),
// the voltage that makes the nominal plant follow the reference exactly
// (in continuous time). The feedback then only corrects what the model
// gets wrong.
#pragma once

#include "aquaservo/core/model.h"
#include "aquaservo/core/scalar.h"

namespace aquaservo::core {

/// Reference state at one tick: what the position should be and how it
/// moves. A plain setpoint is {r, 0, 0, 0}.
template <class T>
struct Reference {
  T position_m;      ///< r
  T velocity_mps;    ///< dr/dt
  T accel_mps2;      ///< d2r/dt2
  T jerk_mps3;       ///< d3r/dt3 (piecewise constant for an S-curve)
};

/// Coefficients of u_ff in the step's scalar type, volts per state unit.
template <class T>
struct FeedforwardGains {
  T per_velocity;  ///< 1 / Kqa, V per m/s
  T per_accel;     ///< 2 delta / (Kqa wn), V per m/s^2
  T per_jerk;      ///< 1 / (Kqa wn^2), V per m/s^3
};

/// Feedforward coefficients of the model p (configure time, double).
template <class T>
constexpr FeedforwardGains<T> make_feedforward(const PlantParams& p = kNominalPlant) {
  const double kqa = p.kqa_mps_per_v;
  return {scalar_from<T>(1.0 / kqa),
          scalar_from<T>(2.0 * p.delta / (kqa * p.wn_rad_s)),
          scalar_from<T>(1.0 / (kqa * p.wn_rad_s * p.wn_rad_s))};
}

/// u_ff for reference ref, volts (unsaturated). Pure, interrupt-safe.
template <class T>
constexpr T feedforward_v(const FeedforwardGains<T>& g, const Reference<T>& ref) {
  return g.per_velocity * ref.velocity_mps + g.per_accel * ref.accel_mps2 +
         g.per_jerk * ref.jerk_mps3;
}

}  // namespace aquaservo::core
