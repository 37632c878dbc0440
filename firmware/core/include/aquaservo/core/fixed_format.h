// The fixed-point format of the step, derived from the design's numbers.
//
// Every signal of the tick is bounded from the gains and the input ranges
// (design code, double, + - * only): with |y| <= P (the stroke), |u| <= U
// (the valve rail) and the reference inside the motion limits,
//  * observer: xbar[k+1] = A xbar[k] + Phi L y[k] + Gamma u[k],
//    A = Phi (I - L C), and xh = (I - L C) xbar + L y. The l1 norm of each
//    impulse response (a sum that converges since eig(A) < 1) times the
//    input bound bounds each state for every input history; the start
//    xbar[0] = [x0, 0, 0] adds the free response from |x0| <= P. The
//    innovation y - xbar_1 is then at most P + bound(xbar_1).
//  * differentiator: z_vel is a convex mix of past y, so |y - z_vel| <= 2P
//    and |vel| <= (b/Ts) 2P; likewise |acc| <= (b/Ts) 2 |vel|max.
//  * measured: the shell's sensor range checks.
//  * the law: |Kp (r - y)| <= Kp 2P, |K (xh - xr)| <= sum |K_i| (X_i + R_i),
//    |u_ff| <= sum |ff_i| R_i; the observer's prediction sums likewise.
// The largest of these and of every gain, B, fixes the integer bits
// I = ceil(log2 B) + kFixedHeadroomBits, and the format is Q(I).(63 - I):
// every intermediate stays below 2^I / 2^kFixedHeadroomBits.
#pragma once

#include "aquaservo/core/controller.h"

namespace aquaservo::core {

/// Integer bits kept above the largest bound: 1 bit, a factor 2.
inline constexpr int kFixedHeadroomBits = 1;

/// The input ranges every bound is taken over.
struct FixedInputs {
  double position_m;     ///< |y|, |r| <= this (the stroke's far end)
  double kp_v_per_m;     ///< the outer gain (the largest accepted at compile time)
  double velocity_mps;   ///< |reference velocity|, |measured velocity| <= this
  double accel_mps2;     ///< |reference acceleration|, |measured acceleration| <= this
  double jerk_mps3;      ///< |reference jerk| <= this
};

/// Bounds of one design's signals, in SI units (docs/design.md lists them).
struct FixedBounds {
  double position_m = 0;     ///< y, r
  double innovation_m = 0;   ///< y - xbar_1
  double state[3] = {};      ///< |xh_i| over every estimator, m, m/s, m/s^2
  double prediction[3] = {}; ///< |xbar_i| (observer)
  double law_v = 0;          ///< the sum before the valve saturation
  double gain = 0;           ///< largest |gain| of any kind
  double product = 0;        ///< largest single product or partial sum
  bool converged = true;     ///< false: the observer's l1 sums did not converge
  /// The largest of all: what the format must hold.
  constexpr double largest() const {
    double m = position_m;
    const double all[] = {innovation_m, state[0], state[1], state[2], prediction[0], prediction[1],
                          prediction[2], law_v, gain, product};
    for (double v : all) m = v > m ? v : m;
    return m;
  }
};

/// Integer bits (sign excluded) a magnitude b needs: the least n with
/// b < 2^n, n >= 0.
constexpr int integer_bits_for(double b) {
  int n = 0;
  double p = 1.0;
  while (p <= b && n < 200) {
    p *= 2.0;
    ++n;
  }
  return n;
}

/// 2^n as a double.
constexpr double pow2(int n) {
  double p = 1.0;
  for (int i = 0; i < n; ++i) p *= 2.0;
  return p;
}

/// Bounds of every step signal for gains g (observer gain g.observer.l,
/// differentiator g.differentiator) over inputs in. Configure time.
constexpr FixedBounds fixed_bounds(const StepGains<double>& g, const FixedInputs& in) {
  FixedBounds r{};
  const double p = in.position_m, u = g.limit_v;
  const auto& o = g.observer;
  // Observer l1 sums: A = Phi (I - L C); responses to y (Phi L), u (Gamma),
  // the start (e1); each read through (I - L C) for xh and raw for xbar.
  Mat<double, 3, 3> ilc = identity<double, 3>();
  for (int i = 0; i < 3; ++i) ilc(i, 0) = ilc(i, 0) - o.l(i, 0);
  const Mat<double, 3, 3> a = o.phi * ilc;
  Vec<double, 3> wy = o.phi * o.l, wu = o.gamma, w0{};
  w0(0, 0) = 1.0;
  double sx[3] = {}, sb[3] = {};
  for (int i = 0; i < 3; ++i) sx[i] = abs_value(o.l(i, 0)) * p;  // the direct term L y
  double last = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const Vec<double, 3> hy = ilc * wy, hu = ilc * wu, h0 = ilc * w0;
    last = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double xb = abs_value(wy(i, 0)) * p + abs_value(wu(i, 0)) * u + abs_value(w0(i, 0)) * p;
      sb[i] += xb;
      sx[i] += abs_value(hy(i, 0)) * p + abs_value(hu(i, 0)) * u + abs_value(h0(i, 0)) * p;
      last += xb;
    }
    if (k > 10 && last < 1e-18) break;
    wy = a * wy;
    wu = a * wu;
    w0 = a * w0;
  }
  r.converged = last < 1e-18;
  r.position_m = p;
  r.innovation_m = p + sb[0];
  // Differentiator and measured rates.
  const double dv = g.differentiator.gain_per_s * 2.0 * p;
  const double da = g.differentiator.gain_per_s * 2.0 * dv;
  const double meas[3] = {p, in.velocity_mps, in.accel_mps2};
  const double diff[3] = {p, dv, da};
  for (int i = 0; i < 3; ++i) {
    r.prediction[i] = sb[i];
    double s = sx[i] > diff[i] ? sx[i] : diff[i];
    r.state[i] = s > meas[i] ? s : meas[i];
  }
  // The law: feedback on the error state, the outer loop, the feedforward.
  const double ref[3] = {p, in.velocity_mps, in.accel_mps2};
  double fb = 0.0, prod = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double t = abs_value(g.k(0, i)) * (r.state[i] + ref[i]);
    fb += t;
    prod = t > prod ? t : prod;
  }
  const auto& f = g.feedforward;
  const double ff = abs_value(f.per_velocity) * in.velocity_mps + abs_value(f.per_accel) * in.accel_mps2 +
                    abs_value(f.per_jerk) * in.jerk_mps3;
  r.law_v = in.kp_v_per_m * 2.0 * p + fb + ff;
  // Observer products: L nu, and the prediction's partial sums (the
  // differentiator's products are its outputs, bounded above).
  for (int i = 0; i < 3; ++i) {
    const double ln = abs_value(o.l(i, 0)) * r.innovation_m;
    double pred = abs_value(o.gamma(i, 0)) * u;
    for (int j = 0; j < 3; ++j) pred += abs_value(o.phi(i, j)) * r.state[j];
    const double m = ln > pred ? ln : pred;
    prod = m > prod ? m : prod;
  }
  r.product = prod > r.law_v ? prod : r.law_v;
  // Gains.
  double gmax = in.kp_v_per_m > u ? in.kp_v_per_m : u;
  const double gains[] = {g.k(0, 0), g.k(0, 1), g.k(0, 2), o.l(0, 0), o.l(1, 0), o.l(2, 0),
                          g.differentiator.gain_per_s, f.per_velocity, f.per_accel, f.per_jerk};
  for (double v : gains) gmax = abs_value(v) > gmax ? abs_value(v) : gmax;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) gmax = abs_value(o.phi(i, j)) > gmax ? abs_value(o.phi(i, j)) : gmax;
  r.gain = gmax;
  return r;
}

/// True when every bound of b stays below 2^integer_bits / 2^headroom:
/// the configure-time refusal for a design (a Kalman gain, an identified
/// plant) whose numbers the compile-time format was not derived from.
constexpr bool fixed_fits(const FixedBounds& b, int integer_bits) {
  return b.converged && b.largest() * pow2(kFixedHeadroomBits) < pow2(integer_bits);
}

}  // namespace aquaservo::core
