// The reference state a profiled move hands the controller each tick, and
// the feedforward command from the inverse of the model of eq. (1)-(3).
//
// The model x1' = x2, x2' = x3, x3' = -wn^2 x2 - 2 delta wn x3 + Kqa wn^2 u
// solved for u along a reference (r, v, a, j) gives
//   u_ff = v / Kqa + 2 delta a / (Kqa wn) + j / (Kqa wn^2),
// the voltage that makes the nominal plant follow the reference exactly
// in continuous time. The valve card holds each command for a tick, so the
// command at t_k is the average of u_ff over [t_k, t_k + Ts) along the
// reference's constant-jerk piece (v + a Ts/2 + j Ts^2/6, a + j Ts/2, j):
// still three coefficients, and no half-tick lag (which left 0.045 mm
// behind a 0.09 m/s move). The feedback then only corrects what the model
// gets wrong.
//
// A valve with dynamics (valve_model.h, w_v'' + 2 z w_v x_v' + w_v^2 x_v =
// w_v^2 u) is inverted too, to the same order: u = x_v + (2 z / w_v) x_v' +
// x_v'' / w_v^2 applied to x_v = u_ff (the reference has no snap) adds
// 2 z / (Kqa w_v) per m/s^2 and 2 z ka / w_v + 1 / (Kqa w_v^2) per m/s^3
// (ka = 2 delta / (Kqa wn)). Without it a 20 Hz valve lags the
// feedforward by about 2 z / w_v = 11 ms: 1.1 mm behind a 0.09 m/s move.
// The ideal valve (w_v = 0) adds nothing.
#pragma once

#include "aquaservo/core/model.h"
#include "aquaservo/core/scalar.h"
#include "aquaservo/core/valve_model.h"

namespace aquaservo::core {

/// Reference state at one tick: what the position should be and how it
/// moves. A plain setpoint is {r, 0, 0, 0}.
template <class T>
struct Reference {
  T position_m;      ///< r
  T velocity_mps;    ///< dr/dt
  T accel_mps2;      ///< d2r/dt2
  T jerk_mps3;       ///< d3r/dt3 over the tick: mean jerk over [t_k, t_k + Ts) (motion::Generator)
};

/// Coefficients of the tick-averaged u_ff in the step's scalar type, volts
/// per state unit of the reference at the tick's start.
template <class T>
struct FeedforwardGains {
  T per_velocity;  ///< 1 / Kqa, V per m/s
  T per_accel;     ///< 2 delta / (Kqa wn) + Ts / (2 Kqa), V per m/s^2
  T per_jerk;      ///< 1 / (Kqa wn^2) + delta Ts / (Kqa wn) + Ts^2 / (6 Kqa), V per m/s^3
};

/// Feedforward coefficients of the model p behind valve v, held over ts_s
/// (configure time, double). ts_s = 0 gives the continuous inverse.
template <class T>
constexpr FeedforwardGains<T> make_feedforward(const PlantParams& p = kNominalPlant,
                                               double ts_s = kControlPeriodS,
                                               const ValveParams& v = {}) {
  const double kv = 1.0 / p.kqa_mps_per_v;
  double ka = 2.0 * p.delta / (p.kqa_mps_per_v * p.wn_rad_s);
  double kj = 1.0 / (p.kqa_mps_per_v * p.wn_rad_s * p.wn_rad_s);
  if (v.dynamic()) {
    kj = kj + 2.0 * v.damping * ka / v.w_rad_s + kv / (v.w_rad_s * v.w_rad_s);
    ka = ka + 2.0 * v.damping * kv / v.w_rad_s;
  }
  return {scalar_from<T>(kv), scalar_from<T>(ka + kv * ts_s / 2.0),
          scalar_from<T>(kj + ka * ts_s / 2.0 + kv * ts_s * ts_s / 6.0)};
}

/// u_ff for reference ref, volts (unsaturated). Pure, interrupt-safe.
template <class T>
constexpr T feedforward_v(const FeedforwardGains<T>& g, const Reference<T>& ref) {
  return g.per_velocity * ref.velocity_mps + g.per_accel * ref.accel_mps2 +
         g.per_jerk * ref.jerk_mps3;
}

}  // namespace aquaservo::core
