#include "aquaservo/plant_sim/loop_margins.h"

#include <cmath>

namespace aquaservo::plant_sim {
namespace {

using cd = std::complex<double>;
using V3 = std::complex<double>[3];

constexpr double kPi = 3.14159265358979323846;

// Solves M x = rhs for a complex 3x3 M by Gaussian elimination with
// partial pivoting (M = zI - ..., never singular off the poles).
void solve3(cd m[3][3], cd rhs[3], cd x[3]) {
  for (int c = 0; c < 3; ++c) {
    int p = c;
    for (int r = c + 1; r < 3; ++r)
      if (std::abs(m[r][c]) > std::abs(m[p][c])) p = r;
    for (int k = 0; k < 3; ++k) std::swap(m[c][k], m[p][k]);
    std::swap(rhs[c], rhs[p]);
    for (int r = c + 1; r < 3; ++r) {
      const cd f = m[r][c] / m[c][c];
      for (int k = c; k < 3; ++k) m[r][k] -= f * m[c][k];
      rhs[r] -= f * rhs[c];
    }
  }
  for (int r = 2; r >= 0; --r) {
    cd s = rhs[r];
    for (int k = r + 1; k < 3; ++k) s -= m[r][k] * x[k];
    x[r] = s / m[r][r];
  }
}

// (zI - F)^-1 g for real 3x3 F and vector g.
void resolvent(const core::Mat<double, 3, 3>& f, const core::Vec<double, 3>& g, cd z, cd x[3]) {
  cd m[3][3], rhs[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i][j] = (i == j ? z : cd(0.0)) - f(i, j);
    rhs[i] = g(i, 0);
  }
  solve3(m, rhs, x);
}

// Plant P(z) = C (zI - Phi)^-1 Gamma, metres per volt.
cd plant_tf(const core::DesignTables& t, cd z) {
  cd x[3];
  resolvent(t.phi, t.gamma, z, x);
  return x[0];
}

// Controller y -> u for the observer and differentiator (r = 0).
cd controller_tf(const params::DesignCheck& d, cd z, double ts_s) {
  const core::DesignTables& t = d.tables;
  const auto& k = d.k_used;
  const double kp = static_cast<double>(d.config.kp_v_per_m);
  if (d.config.estimator == core::Estimator::kDifferentiator) {
    const double b = 1.0 - core::filter_pole(static_cast<double>(d.config.pf_rad_s), ts_s);
    const cd dz = (b / ts_s) * (z - 1.0) / (z - 1.0 + b);
    return -(kp + k(0, 0)) - k(0, 1) * dz - k(0, 2) * dz * dz;
  }
  // Current observer: z xbar = Phi xh + Gamma u, xh = (I - L C) xbar + L y,
  // u = -Kp y - K xh. Eliminating xh: (zI - F) xbar = g y with
  // F = (Phi - Gamma K)(I - L C), g = (Phi - Gamma K) L - Gamma Kp.
  const core::Mat<double, 3, 3> pk = t.phi - t.gamma * k;
  const core::Mat<double, 3, 3> ilc = core::identity<double, 3>() - t.ld * t.c;
  const core::Mat<double, 3, 3> f = pk * ilc;
  core::Vec<double, 3> g = pk * t.ld;
  for (int i = 0; i < 3; ++i) g(i, 0) -= t.gamma(i, 0) * kp;
  cd xbar[3];
  resolvent(f, g, z, xbar);
  // u = -Kp y - K ((I - L C) xbar + L y)
  cd u = -kp;
  for (int i = 0; i < 3; ++i) {
    cd xh = t.ld(i, 0);
    for (int j = 0; j < 3; ++j) xh += ilc(i, j) * xbar[j];
    u -= k(0, i) * xh;
  }
  return u;
}

cd at(double w, double ts_s) { return std::polar(1.0, w * ts_s); }

}  // namespace

cd loop_return_ratio(const params::DesignCheck& d, double w, double ts_s) {
  const cd z = at(w, ts_s);
  if (d.config.estimator == core::Estimator::kMeasured) {
    // u = -(K + Kp C) x: L = (K + Kp C)(zI - Phi)^-1 Gamma.
    cd x[3];
    resolvent(d.tables.phi, d.tables.gamma, z, x);
    const double kp = static_cast<double>(d.config.kp_v_per_m);
    return (d.k_used(0, 0) + kp) * x[0] + d.k_used(0, 1) * x[1] + d.k_used(0, 2) * x[2];
  }
  return -controller_tf(d, z, ts_s) * plant_tf(d.tables, z);
}

cd noise_to_valve(const params::DesignCheck& d, double w, double ts_s) {
  const cd z = at(w, ts_s);
  const cd l = loop_return_ratio(d, w, ts_s);
  // Noise enters where y does: through the whole controller, or for the
  // measured estimator through the Kp and K1 position terms only.
  const cd c_noise = d.config.estimator == core::Estimator::kMeasured
                         ? cd(-(static_cast<double>(d.config.kp_v_per_m) + d.k_used(0, 0)))
                         : controller_tf(d, z, ts_s);
  return c_noise / (1.0 + l);
}

LoopMargins loop_margins(const params::DesignCheck& d, double ts_s) {
  LoopMargins m;
  const int n = 20000;
  const double lo = 0.1, hi = 0.99999 * kPi / ts_s;
  const auto w_at = [&](int i) { return lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)); };
  // Refines a sign change of f between wa and wb by bisection.
  const auto refine = [&](auto f, double wa, double wb) {
    double fa = f(wa);
    for (int it = 0; it < 80; ++it) {
      const double wm = std::sqrt(wa * wb);
      const double fm = f(wm);
      if ((fm < 0) == (fa < 0)) {
        wa = wm;
        fa = fm;
      } else {
        wb = wm;
      }
    }
    return std::sqrt(wa * wb);
  };
  const auto mag_minus_1 = [&](double w) { return std::abs(loop_return_ratio(d, w, ts_s)) - 1.0; };
  const auto imag = [&](double w) { return loop_return_ratio(d, w, ts_s).imag(); };
  cd prev = loop_return_ratio(d, w_at(0), ts_s);
  for (int i = 1; i < n; ++i) {
    const double wa = w_at(i - 1), wb = w_at(i);
    const cd cur = loop_return_ratio(d, wb, ts_s);
    if ((std::abs(prev) - 1.0 < 0) != (std::abs(cur) - 1.0 < 0)) {
      const double wc = refine(mag_minus_1, wa, wb);
      double pm = 180.0 + std::arg(loop_return_ratio(d, wc, ts_s)) * 180.0 / kPi;
      if (pm > 180.0) pm -= 360.0;
      if (!m.has_phase_margin || std::fabs(pm) < std::fabs(m.phase_margin_deg)) {
        m.has_phase_margin = true;
        m.phase_margin_deg = pm;
        m.gain_crossover_rad_s = wc;
      }
    }
    if ((prev.imag() < 0) != (cur.imag() < 0) && (prev.real() < 0 || cur.real() < 0)) {
      const double wp = refine(imag, wa, wb);
      const cd lp = loop_return_ratio(d, wp, ts_s);
      if (lp.real() < 0 && std::abs(lp) < 1.0) {
        const double gm = 1.0 / std::abs(lp);
        if (!m.has_gain_margin || gm < m.gain_margin) {
          m.has_gain_margin = true;
          m.gain_margin = gm;
          m.phase_crossover_rad_s = wp;
        }
      }
    }
    prev = cur;
  }
  // At Nyquist (z = -1) L is real: a negative value there is a phase
  // crossover without a sign change inside the sweep.
  const cd ln = loop_return_ratio(d, kPi / ts_s, ts_s);
  if (ln.real() < 0 && std::abs(ln) < 1.0 && (!m.has_gain_margin || 1.0 / std::abs(ln) < m.gain_margin)) {
    m.has_gain_margin = true;
    m.gain_margin = 1.0 / std::abs(ln);
    m.phase_crossover_rad_s = kPi / ts_s;
  }
  return m;
}

NoiseGain noise_gain(const params::DesignCheck& d, double ts_s) {
  const int n = 20000;
  double su = 0.0, sy = 0.0;
  for (int i = 0; i <= n; ++i) {
    // Midpoint-shifted grid: theta = 0 is the integrator's pole for the
    // position transfer, so sample (i + 0.5)/n of the band instead.
    if (i == n) break;
    const double theta = kPi * (static_cast<double>(i) + 0.5) / n;
    const double w = theta / ts_s;
    const cd tu = noise_to_valve(d, w, ts_s);
    const cd ty = plant_tf(d.tables, at(w, ts_s)) * tu;
    su += std::norm(tu);
    sy += std::norm(ty);
  }
  // (1/pi) int_0^pi |T|^2 d theta by the midpoint rule: mean of |T|^2.
  return {std::sqrt(su / n), std::sqrt(sy / n)};
}

}  // namespace aquaservo::plant_sim
