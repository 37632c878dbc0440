// Velocity and acceleration estimators of sections 5 and 6, each a small
// fixed-size state with an update that uses + - * only.
#pragma once

#include "aquaservo/core/linalg.h"
#include "aquaservo/core/scalar.h"

namespace aquaservo::core {

/// Current-form discrete Luenberger observer (Franklin & Powell):
///   correct:  xh[k] = xbar[k] + L (y[k] - C xbar[k])
///   predict:  xbar[k+1] = Phi xh[k] + Gamma u[k]
/// The correction uses the sample taken this tick, so the estimate that
/// feeds u[k] carries no extra sample of delay; the error obeys
/// e[k+1] = (Phi - L C Phi) e[k].
template <class T>
struct CurrentObserver {
  Mat<T, 3, 3> phi;   ///< model state transition e^(A Ts)
  Vec<T, 3> gamma;    ///< model input vector, state units per volt
  Vec<T, 3> l;        ///< current-form gain Ld, state units per metre of innovation
  Vec<T, 3> xbar{};   ///< prediction for the coming tick

  /// Starts the prediction at position x0_m, at rest.
  constexpr void reset(T x0_m) {
    xbar = Vec<T, 3>{};
    xbar(0, 0) = x0_m;
  }
  /// Corrects the prediction with the measured position; returns xh[k].
  constexpr Vec<T, 3> correct(T y_m) const {
    const T innovation = y_m - xbar(0, 0);
    Vec<T, 3> xh{};
    for (int i = 0; i < 3; ++i) xh(i, 0) = xbar(i, 0) + l(i, 0) * innovation;
    return xh;
  }
  /// Propagates the corrected estimate through the model with the applied u.
  /// Position integrates velocity (A's first column is zero), so Phi's first
  /// column is exactly [1, 0, 0]^T for every plant: those three terms are
  /// skipped, which changes no result bit (1 x = x, 0 x + y = y).
  constexpr void predict(const Vec<T, 3>& xh, T u_v) {
    const T x1 = xh(0, 0), x2 = xh(1, 0), x3 = xh(2, 0);
    xbar(0, 0) = x1 + phi(0, 1) * x2 + phi(0, 2) * x3 + gamma(0, 0) * u_v;
    xbar(1, 0) = phi(1, 1) * x2 + phi(1, 2) * x3 + gamma(1, 0) * u_v;
    xbar(2, 0) = phi(2, 1) * x2 + phi(2, 2) * x3 + gamma(2, 0) * u_v;
  }
};

/// Section 6: velocity as a filtered derivative of the position, and
/// acceleration as the same filter applied to that velocity. Each stage
/// low-passes its input with the exact ZOH of pf/(s + pf),
///   z[k+1] = z[k] + b (in[k] - z[k]),  b = 1 - e^(-pf Ts),
/// and outputs the backward difference of the low-passed signal,
/// (z[k+1] - z[k]) / Ts = (b / Ts)(in[k] - z[k]). In z this is
/// (b/Ts)(1 - z^-1)/(1 - a z^-1), a = 1 - b: unit slope on a ramp (exactly,
/// unlike pf (in - z)) and pf s/(s + pf) as Ts -> 0.
template <class T>
struct FilteredDifferentiator {
  T gain_per_s;  ///< b / Ts, 1/s (-> pf as Ts -> 0)
  T b;           ///< 1 - e^(-pf Ts)
  T z_vel{};  ///< low-passed position, m
  T z_acc{};  ///< low-passed velocity, m/s

  /// Primes the filters at a constant position so the first derivative is 0.
  constexpr void reset(T y_m) {
    z_vel = y_m;
    z_acc = T(0);
  }
  /// Consumes one position sample; returns [y, velocity, acceleration].
  constexpr Vec<T, 3> update(T y_m) {
    const T dv = y_m - z_vel;
    const T vel = gain_per_s * dv;
    const T da = vel - z_acc;
    const T acc = gain_per_s * da;
    z_vel = z_vel + b * dv;
    z_acc = z_acc + b * da;
    Vec<T, 3> x{};
    x(0, 0) = y_m;
    x(1, 0) = vel;
    x(2, 0) = acc;
    return x;
  }
};

}  // namespace aquaservo::core
