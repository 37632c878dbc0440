// Steady-state Kalman gain for the current-form observer (estimators.h).
//
// The observer keeps its structure: correct x^ = xbar + L (y - xbar1),
// predict xbar' = Phi x^ + Gamma u. Only L changes: instead of placing the
// poles of Phi - L C Phi, it minimises the estimation error variance for a
// stated sensor noise and plant disturbance. The a-priori covariance P
// solves the filter's discrete algebraic Riccati equation (DARE)
//   P = Phi P Phi^T - Phi P C^T (C P C^T + R)^-1 C P Phi^T + Qd,
// and L = P C^T / S with the innovation variance S = C P C^T + R.
//
// Everything is constexpr and uses + - * / only, so a board image gets its
// gain at compile time and the host computes it at run time with the same
// bits (design time only: it divides and iterates).
#pragma once

#include <cstddef>

#include "aquaservo/core/design.h"
#include "aquaservo/core/linalg.h"

namespace aquaservo::core {

/// The noise model a Kalman gain is designed for.
///
/// Measurement: y = x1 + v, v white with variance R = sigma^2 + q^2/12
/// (sensor noise plus the uniform rounding error of a converter step q).
///
/// Process: an unknown load force changes the load pressure, and through
/// the valve's flow-pressure coefficient the flow, exactly as an offset on
/// the valve command would. It is modelled as an equivalent valve-input
/// disturbance d(t), continuous white noise of intensity
/// disturbance_v_rt_hz^2 (V^2 s), entering where u enters: x3' += b3 d.
struct KalmanNoise {
  double noise_std_m = 0.0;     ///< sensor noise standard deviation sigma, m
  double resolution_m = 0.0;    ///< converter step q, m
  double disturbance_v_rt_hz = 0.0;  ///< disturbance density, V/sqrt(Hz)
};

/// Default disturbance density, V/sqrt(Hz): over one 1 ms tick it is a
/// 0.03 V rms equivalent-valve offset (0.3 % of the +/-10 V span; 0.3 mm/s
/// of piston speed through Kqa). See docs/design.md, "Kalman estimator".
inline constexpr double kDefaultDisturbanceVRtHz = 1e-3;

/// Measurement variance R = sigma^2 + q^2 / 12, m^2.
constexpr double measurement_variance(const KalmanNoise& n) {
  return n.noise_std_m * n.noise_std_m + n.resolution_m * n.resolution_m / 12.0;
}

/// Exact discretisation of continuous white noise of intensity qc entering
/// the state through column g over ts_s (Van Loan): with
/// M = [[-A, g qc g^T], [0, A^T]] ts and e^M = [[., F12], [0, F22]],
/// Qd = F22^T F12 = int_0^ts e^(A s) g qc g^T e^(A^T s) ds. Symmetrised.
template <std::size_t N>
constexpr Mat<double, N, N> discrete_process_noise(const Mat<double, N, N>& a,
                                                   const Vec<double, N>& g, double qc,
                                                   double ts_s) {
  Mat<double, 2 * N, 2 * N> m{};
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = 0; j < N; ++j) {
      m(i, j) = -a(i, j) * ts_s;
      m(i, N + j) = g(i, 0) * qc * g(j, 0) * ts_s;
      m(N + i, N + j) = a(j, i) * ts_s;
    }
  const auto e = mat_exp(m);
  Mat<double, N, N> f12{}, f22t{};
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = 0; j < N; ++j) {
      f12(i, j) = e(i, N + j);
      f22t(i, j) = e(N + j, N + i);
    }
  const auto qd = f22t * f12;
  return 0.5 * (qd + transpose(qd));
}

/// Result of the DARE solution.
struct KalmanGain {
  Vec<double, 3> l;        ///< current-form gain, state units per metre of innovation
  Mat<double, 3, 3> p;     ///< steady-state a-priori covariance P (m, m/s, m/s^2)
  Mat<double, 3, 3> qd;    ///< discrete process noise the design used
  double r_m2;             ///< measurement variance R, m^2
  double s_m2;             ///< innovation variance S = C P C^T + R, m^2 (for chi-square monitors)
  double residual;         ///< DARE residual, relative to |P| in balanced units
  int iterations;          ///< doubling steps taken
  bool ok;                 ///< converged, residual below 1e-9 and Phi - L C Phi stable
};

/// Schur stability of a real 3x3 matrix by Jury's test on its
/// characteristic polynomial z^3 + a1 z^2 + a2 z + a3 (no eigenvalues needed).
constexpr bool schur_stable(const Mat<double, 3, 3>& m) {
  const double tr = m(0, 0) + m(1, 1) + m(2, 2);
  const double minors = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) + m(0, 0) * m(2, 2) -
                        m(0, 2) * m(2, 0) + m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
  const double det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
                     m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
                     m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
  const double a1 = -tr, a2 = minors, a3 = -det;
  return 1.0 + a1 + a2 + a3 > 0.0 && 1.0 - a1 + a2 - a3 > 0.0 && abs_value(a3) < 1.0 &&
         1.0 - a3 * a3 > abs_value(a2 - a1 * a3);
}

/// Most doubling steps kalman_gain() takes. Doubling converges
/// quadratically once the iterate is near P (step k covers 2^k Riccati
/// steps), so 2^60 Riccati steps is far beyond any reachable horizon.
inline constexpr int kMaxDoublingSteps = 60;

/// Steady-state Kalman gain for x[k+1] = Phi x + w (cov qd), y = x1 + v
/// (var r_m2 > 0), by the structure-preserving doubling algorithm on the
/// DARE X = A^T X (I + G X)^-1 A + H with A = Phi^T, G = C^T C, H = Qd/R.
/// The state is balanced first by T = diag(1, ts, ts^2) (m, m, m): in SI
/// units the entries of P span 12 decades, in balanced units about two.
/// Stops when the iterate changes by less than 1e-14 relative (infinity
/// norm), or after kMaxDoublingSteps (ok false).
constexpr KalmanGain kalman_gain(const Mat<double, 3, 3>& phi, const Mat<double, 3, 3>& qd,
                                 double r_m2, double ts_s) {
  KalmanGain out{};
  out.qd = qd;
  out.r_m2 = r_m2;
  if (!(r_m2 > 0.0) || !(ts_s > 0.0)) return out;
  const double t[3] = {1.0, ts_s, ts_s * ts_s};
  Mat<double, 3, 3> a{}, h{}, g{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      a(j, i) = phi(i, j) * t[i] / t[j];    // A = (T Phi T^-1)^T
      h(i, j) = qd(i, j) * t[i] * t[j] / r_m2;  // T Qd T / R
    }
  g(0, 0) = 1.0;  // C T^-1 = C: position is not rescaled
  const auto id = identity<double, 3>();
  bool converged = false;
  int k = 0;
  for (; k < kMaxDoublingSteps && !converged; ++k) {
    const auto w = inverse(id + g * h);
    if (!w.ok) return out;
    const auto wa = w.value * a;
    const auto a1 = a * wa;
    auto g1 = g + a * (w.value * g) * transpose(a);
    auto h1 = h + transpose(a) * h * wa;
    g1 = 0.5 * (g1 + transpose(g1));
    h1 = 0.5 * (h1 + transpose(h1));
    converged = norm_inf(h1 - h) <= 1e-14 * norm_inf(h1);
    a = a1;
    g = g1;
    h = h1;
  }
  out.iterations = k;
  // Back to SI: P = R T^-1 X T^-1; gain and innovation variance.
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) out.p(i, j) = r_m2 * h(i, j) / (t[i] * t[j]);
  out.s_m2 = out.p(0, 0) + r_m2;
  for (std::size_t i = 0; i < 3; ++i) out.l(i, 0) = out.p(i, 0) / out.s_m2;

  // Residual in balanced units with R = 1: X - (F X F^T - F X e1 e1^T X F^T / s + H0).
  Mat<double, 3, 3> f{}, h0{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      f(i, j) = phi(i, j) * t[i] / t[j];
      h0(i, j) = qd(i, j) * t[i] * t[j] / r_m2;
    }
  const double s = h(0, 0) + 1.0;
  Vec<double, 3> fx0{};  // F X e1
  const auto fx = f * h;
  for (std::size_t i = 0; i < 3; ++i) fx0(i, 0) = fx(i, 0);
  const auto rhs = fx * transpose(f) - (1.0 / s) * (fx0 * transpose(fx0)) + h0;
  out.residual = norm_inf(h - rhs) / norm_inf(h);

  RowVec<double, 3> c{};
  c(0, 0) = 1.0;
  const auto err = phi - out.l * (c * phi);
  out.ok = converged && out.residual < 1e-9 && schur_stable(err);
  return out;
}

/// The whole Kalman design for plant matrices (a, b) and their ZOH phi:
/// disturbance through b (see KalmanNoise), Van Loan Qd, DARE, gain.
constexpr KalmanGain design_kalman(const Mat<double, 3, 3>& a, const Vec<double, 3>& b,
                                   const Mat<double, 3, 3>& phi, const KalmanNoise& n,
                                   double ts_s) {
  const double qc = n.disturbance_v_rt_hz * n.disturbance_v_rt_hz;
  return kalman_gain(phi, discrete_process_noise(a, b, qc, ts_s), measurement_variance(n), ts_s);
}

}  // namespace aquaservo::core
