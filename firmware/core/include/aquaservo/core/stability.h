// Nominal closed-loop stability at the control rate: the linear loop
// (plant = nominal model, no saturation) with the configured estimator,
// Kp and feedback design, as one discrete state matrix; its characteristic
// polynomial (Faddeev-LeVerrier), the Schur-Cohn test that decides whether
// every eigenvalue lies strictly inside the unit circle, and the
// eigenvalues themselves (Durand-Kerner) for reporting. Design code:
// double, + - * / only (no libm), constexpr, configure time only.
#pragma once

#include "aquaservo/core/config.h"
#include "aquaservo/core/gains.h"
#include "aquaservo/core/linalg.h"
#include "aquaservo/core/roots.h"  // core::Complex, shared with the design check

namespace aquaservo::core {

/// Order of the closed-loop matrix: plant (3) + estimator state (3 for the
/// observer's prediction, 2 for the differentiator's filters, padded with
/// zero rows: each padding adds an eigenvalue at 0).
inline constexpr int kLoopOrder = 6;

/// The closed loop x[k+1] = M x[k] with r = 0, nominal plant d, gains of cfg.
constexpr Mat<double, kLoopOrder, kLoopOrder> closed_loop_matrix(
    const ControllerConfig& cfg, const DesignTables& d = kDesign, double ts_s = kControlPeriodS) {
  using M6 = Mat<double, kLoopOrder, kLoopOrder>;
  const RowVec<double, 3> k = cfg.design == Design::kDiscrete ? d.kd : d.k;
  const double kp = static_cast<double>(cfg.kp_v_per_m);
  // u = row . state, in the augmented state [x; estimator state].
  double u[kLoopOrder]{};
  M6 m{};
  switch (cfg.estimator) {
    case Estimator::kMeasured:
      u[0] = -kp - k(0, 0);
      u[1] = -k(0, 1);
      u[2] = -k(0, 2);
      break;
    case Estimator::kObserver: {
      // xh = (I - L C) xbar + L C x;  u = -Kp C x - K xh.
      u[0] = -kp;
      for (int j = 0; j < 3; ++j) {
        u[0] -= k(0, j) * d.ld(j, 0);
        for (int i = 0; i < 3; ++i) {
          const double ilc = (i == j ? 1.0 : 0.0) - (j == 0 ? d.ld(i, 0) : 0.0);
          u[3 + j] -= k(0, i) * ilc;
        }
      }
      // xbar' = Phi xh + Gamma u = Phi L C x + Phi (I - L C) xbar + Gamma u.
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m(3 + i, 0) += d.phi(i, j) * d.ld(j, 0);
        for (int j = 0; j < 3; ++j)
          for (int l = 0; l < 3; ++l) {
            const double ilc = (l == j ? 1.0 : 0.0) - (j == 0 ? d.ld(l, 0) : 0.0);
            m(3 + i, 3 + j) += d.phi(i, l) * ilc;
          }
      }
      break;
    }
    case Estimator::kDifferentiator: {
      // States 3, 4 = z_vel, z_acc. vel = g (x1 - zv), acc = g (vel - za).
      const double b = 1.0 - filter_pole(static_cast<double>(cfg.pf_rad_s), ts_s);
      const double g = b / ts_s;
      const double vel[kLoopOrder] = {g, 0, 0, -g, 0, 0};
      const double acc[kLoopOrder] = {g * g, 0, 0, -g * g, -g, 0};
      for (int j = 0; j < kLoopOrder; ++j)
        u[j] = -(j == 0 ? kp + k(0, 0) : 0.0) - k(0, 1) * vel[j] - k(0, 2) * acc[j];
      m(3, 0) = b;
      m(3, 3) = 1.0 - b;
      for (int j = 0; j < kLoopOrder; ++j) m(4, j) = b * vel[j];
      m(4, 4) += 1.0 - b;
      break;
    }
  }
  // Plant rows: x' = Phi x + Gamma u; the observer's prediction gets the
  // same Gamma u.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = d.phi(i, j);
    for (int j = 0; j < kLoopOrder; ++j) {
      m(i, j) += d.gamma(i, 0) * u[j];
      if (cfg.estimator == Estimator::kObserver) m(3 + i, j) += d.gamma(i, 0) * u[j];
    }
  }
  return m;
}

/// Schur-Cohn: true when every root of sum c[i] z^i (degree N, c[N] != 0)
/// lies strictly inside the unit circle. Each step needs |c0| < |cN| and
/// recurses on (cN p(z) - c0 p*(z)) / z.
template <int N>
constexpr bool schur_stable(const double (&c)[N + 1]) {
  double a[N + 1]{};
  for (int i = 0; i <= N; ++i) a[i] = c[i];
  for (int n = N; n >= 1; --n) {
    const double lead = a[n], tail = a[0];
    if (!(abs_value(tail) < abs_value(lead))) return false;
    double b[N + 1]{};
    for (int j = 0; j < n; ++j) b[j] = lead * a[j + 1] - tail * a[n - 1 - j];
    for (int j = 0; j <= N; ++j) a[j] = j < n ? b[j] : 0.0;
  }
  return true;
}

/// Largest |eigenvalue|^2 of the nominal closed loop (reporting), by the
/// project's one eigenvalue routine (roots.h).
constexpr double spectral_radius_sq(const ControllerConfig& cfg) {
  return max_norm2(eig(closed_loop_matrix(cfg)));
}

/// True when the nominal closed loop of cfg is asymptotically stable at
/// 1 kHz (Schur-Cohn on its characteristic polynomial). cfg's fields must
/// already be in range.
constexpr bool nominal_loop_stable(const ControllerConfig& cfg) {
  // roots.h gives [1, c1, ..., cN] highest power first; Schur-Cohn takes
  // sum c[i] z^i, lowest first.
  const auto hi_first = char_poly(closed_loop_matrix(cfg));
  double c[kLoopOrder + 1]{};
  for (int i = 0; i <= kLoopOrder; ++i) c[i] = hi_first(0, static_cast<std::size_t>(kLoopOrder - i));
  return schur_stable<kLoopOrder>(c);
}

/// The device's configuration check: every field in range (validate()),
/// then the nominal closed loop stable at 1 kHz, else kUnstable. The target
/// applies it to a configuration frame and aquasim run to its flags; the
/// paper study (section 6, p_f = 100 rad/s, unstable by design) runs the
/// loop directly and is not a device configuration. Configure time only.
constexpr ConfigError validate_design(const ControllerConfig& cfg) {
  const ConfigError e = validate(cfg);
  if (e != ConfigError::kOk) return e;
  return nominal_loop_stable(cfg) ? ConfigError::kOk : ConfigError::kUnstable;
}

}  // namespace aquaservo::core
