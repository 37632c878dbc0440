// Noise gain of the sampled closed loop: how many volts of valve command a
// metre of position-sensor noise produces, for a given observer gain.
//
// The loop at tick k (linear, r = 0, no saturation):
//   y = x1 + v,  x^ = xbar + L (y - xbar1),  u = -Kp y - K x^,
//   x' = Phi x + Gamma u,  xbar' = Phi x^ + Gamma u.
// With z = [x; xbar] this is z' = Acl z + Bv v, u = Ccl z + Dv v. For
// white v of unit variance, the rms of u is sqrt(Dv^2 + sum_k h_k^2) with
// the impulse response h_k = Ccl Acl^(k-1) Bv; sum_k |h_k| (plus |Dv|) is
// the largest |u| a bounded error |v| <= 1 can force (quantisation).
#pragma once

#include "aquaservo/core/linalg.h"

namespace aquaservo::core {

/// sqrt(x) for x >= 0 without libm (Newton from a power-of-two start),
/// correct to a few ulp. Design time only.
constexpr double sqrt_scalar(double x) {
  if (!(x > 0.0)) return 0.0;
  double g = 1.0;
  while (g * g > x) g = g * 0.5;
  while (g * g * 4.0 < x) g = g * 2.0;
  for (int i = 0; i < 60; ++i) {
    const double n = 0.5 * (g + x / g);
    if (n == g) break;
    g = n;
  }
  return g;
}

/// Noise gains of one closed loop.
struct NoiseGain {
  double rms_v_per_m;   ///< rms u per rms of white position noise, V/m
  double peak_v_per_m;  ///< largest |u| per metre of bounded position error, V/m
  double direct_v_per_m;  ///< Dv = -(Kp + K L): the part that reaches u in the same tick
  int ticks;            ///< impulse-response length summed
  bool ok;              ///< the impulse response decayed below 1e-14 of its peak
};

/// Longest impulse response noise_gain() sums (10 s at 1 kHz); the
/// slowest closed-loop pole of the paper's loop decays in about 1000 ticks.
inline constexpr int kNoiseGainMaxTicks = 10000;

/// Noise gain of the loop of plant (phi, gamma) with feedback k, outer
/// gain kp_v_per_m and current-form observer gain l (see the header).
constexpr NoiseGain noise_gain(const Mat<double, 3, 3>& phi, const Vec<double, 3>& gamma,
                               const RowVec<double, 3>& k, double kp_v_per_m,
                               const Vec<double, 3>& l) {
  // x^ = (I - L C) xbar + L C x + L v;  u = -(Kp C + K L C) x - K (I - L C) xbar - (Kp + K L) v.
  RowVec<double, 3> c{};
  c(0, 0) = 1.0;
  const auto ilc = identity<double, 3>() - l * c;
  const double kl = (k * l)(0, 0);
  RowVec<double, 3> cu_x = -1.0 * (kp_v_per_m * c + kl * c);
  RowVec<double, 3> cu_xb = -1.0 * (k * ilc);
  const double dv = -(kp_v_per_m + kl);
  Mat<double, 6, 6> acl{};
  Vec<double, 6> bv{};
  RowVec<double, 6> ccl{};
  const auto phi_lc = phi * (l * c);
  const auto phi_ilc = phi * ilc;
  const auto phi_l = phi * l;
  for (int i = 0; i < 3; ++i) {
    ccl(0, i) = cu_x(0, i);
    ccl(0, 3 + i) = cu_xb(0, i);
    bv(i, 0) = gamma(i, 0) * dv;
    bv(3 + i, 0) = phi_l(i, 0) + gamma(i, 0) * dv;
    for (int j = 0; j < 3; ++j) {
      acl(i, j) = phi(i, j) + gamma(i, 0) * cu_x(0, j);
      acl(i, 3 + j) = gamma(i, 0) * cu_xb(0, j);
      acl(3 + i, j) = phi_lc(i, j) + gamma(i, 0) * cu_x(0, j);
      acl(3 + i, 3 + j) = phi_ilc(i, j) + gamma(i, 0) * cu_xb(0, j);
    }
  }
  NoiseGain out{};
  out.direct_v_per_m = dv;
  double sum2 = dv * dv, sum1 = abs_value(dv), peak = abs_value(dv);
  Vec<double, 6> z = bv;
  int n = 0;
  bool decayed = false;
  for (; n < kNoiseGainMaxTicks; ++n) {
    const double h = (ccl * z)(0, 0);
    sum2 = sum2 + h * h;
    sum1 = sum1 + abs_value(h);
    if (abs_value(h) > peak) peak = abs_value(h);
    // Decayed when the whole state (not one output sample) is negligible.
    if (n > 10 && norm_inf(ccl) * norm_inf(z) < 1e-14 * peak) {
      decayed = true;
      break;
    }
    z = acl * z;
  }
  out.rms_v_per_m = sqrt_scalar(sum2);
  out.peak_v_per_m = sum1;
  out.ticks = n;
  out.ok = decayed;
  return out;
}

}  // namespace aquaservo::core
