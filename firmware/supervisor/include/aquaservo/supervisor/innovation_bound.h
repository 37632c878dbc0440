// The innovation scale of the observer monitor, derived from the sensor
// noise: configure-time design code (double, + - * / only, no libm).
//
// With white measurement noise v (std dev sigma) and the current-form
// observer, the prediction error e = x - xbar obeys
//   e[k+1] = Phi (I - Ld C) e[k] - Phi Ld v[k],
// so its steady covariance P solves P = A P A' + sigma^2 Phi Ld Ld' Phi',
// A = Phi (I - Ld C), and the innovation nu = C e + v has variance
//   S = C P C' + sigma^2.
// Model error (the plant is never the model) adds a deterministic part
// that does not shrink with the noise: floor_m, added in quadrature.
#pragma once

#include "aquaservo/core/controller.h"
#include "aquaservo/core/gains.h"
#include "aquaservo/core/linalg.h"

namespace aquaservo::supervisor {

/// Square root by Newton's method from a power-of-4 start; x >= 0.
constexpr double sqrt_newton(double x) {
  if (!(x > 0.0)) return 0.0;
  double r = 1.0;
  while (r * r > x) r *= 0.5;
  while (r * r * 4.0 < x) r *= 2.0;
  for (int i = 0; i < 60; ++i) r = 0.5 * (r + x / r);
  return r;
}

/// S / sigma^2 for a current-form observer with gain l on plant phi: the
/// innovation variance per unit measurement-noise variance (> 1: the
/// prediction error adds to v); white measurement noise only.
constexpr double innovation_variance_ratio(const core::Mat<double, 3, 3>& phi, const core::Vec<double, 3>& l) {
  using M = core::Mat<double, 3, 3>;
  M lc{};
  for (int i = 0; i < 3; ++i) lc(i, 0) = l(i, 0);  // L C, C = [1 0 0]
  const M a = phi * (core::identity<double, 3>() - lc);
  const core::Vec<double, 3> pl = phi * l;
  const M q = pl * core::transpose(pl);
  M p{};
  // eig(A) = eig(Phi - Ld C Phi) <= 0.55: 200 iterations converge to
  // 0.55^400, far below double precision.
  for (int i = 0; i < 200; ++i) p = a * p * core::transpose(a) + q;
  return p(0, 0) + 1.0;
}

/// The same for the design's pole-placement observer gain Ld.
constexpr double innovation_variance_ratio(const core::DesignTables& d = core::kDesign) {
  return innovation_variance_ratio(d.phi, d.ld);
}

/// Innovation standard deviation sqrt(S + floor^2), metres, for sensor
/// noise sigma_m and a model-error floor floor_m (pole-placement observer).
constexpr double innovation_sigma_m(double sigma_m, double floor_m,
                                    const core::DesignTables& d = core::kDesign) {
  return sqrt_newton(sigma_m * sigma_m * innovation_variance_ratio(d) + floor_m * floor_m);
}

/// Innovation standard deviation from a Kalman design's innovation
/// variance S = C P C' + R (core::KalmanGain::s_m2, also
/// core::StepGains::innovation_var_m2): sqrt(S + floor^2), metres. S holds
/// the designed sensor noise and the designed disturbance, so the
/// normalised innovation is chi-square(1) when the plant matches the
/// noise model the filter was designed for.
constexpr double kalman_innovation_sigma_m(double s_m2, double floor_m) {
  return sqrt_newton(s_m2 + floor_m * floor_m);
}

/// The innovation scale for a validated controller configuration: the
/// Kalman design's S with kalman_floor_m when the observer gain is Kalman,
/// else the pole-placement observer's S for sensor noise sigma_m with
/// poles_floor_m (floors added in quadrature). Configure time (designs the
/// Kalman gain again).
constexpr double innovation_sigma_for(const core::ControllerConfig& cfg, double sigma_m,
                                      double poles_floor_m, double kalman_floor_m,
                                      const core::DesignTables& d = core::kDesign) {
  if (cfg.observer_gain == core::ObserverGain::kKalman)
    return kalman_innovation_sigma_m(
        core::design_kalman(d.a, d.b, d.phi, core::kalman_noise(cfg), core::kControlPeriodS).s_m2,
        kalman_floor_m);
  return innovation_sigma_m(sigma_m, poles_floor_m, d);
}

}  // namespace aquaservo::supervisor
