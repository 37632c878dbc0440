#include "aquaservo/plant_sim/loop_margins.h"

#include <cmath>
#include <functional>

#include "aquaservo/core/design.h"
#include "aquaservo/plant_sim/analysis.h"

namespace aquaservo::plant_sim {
namespace {

using cd = std::complex<double>;

constexpr double kPi = 3.14159265358979323846;

// Solves M x = rhs for a complex N x N M by Gaussian elimination with
// partial pivoting (M = zI - ..., never singular off the poles).
template <int N>
void solve(cd (&m)[N][N], cd (&rhs)[N], cd (&x)[N]) {
  for (int c = 0; c < N; ++c) {
    int p = c;
    for (int r = c + 1; r < N; ++r)
      if (std::abs(m[r][c]) > std::abs(m[p][c])) p = r;
    for (int k = 0; k < N; ++k) std::swap(m[c][k], m[p][k]);
    std::swap(rhs[c], rhs[p]);
    for (int r = c + 1; r < N; ++r) {
      const cd f = m[r][c] / m[c][c];
      for (int k = c; k < N; ++k) m[r][k] -= f * m[c][k];
      rhs[r] -= f * rhs[c];
    }
  }
  for (int r = N - 1; r >= 0; --r) {
    cd s = rhs[r];
    for (int k = r + 1; k < N; ++k) s -= m[r][k] * x[k];
    x[r] = s / m[r][r];
  }
}

// (zI - F)^-1 g for real N x N F and vector g.
template <int N>
void resolvent(const core::Mat<double, N, N>& f, const core::Vec<double, N>& g, cd z, cd (&x)[N]) {
  cd m[N][N], rhs[N];
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) m[i][j] = (i == j ? z : cd(0.0)) - f(i, j);
    rhs[i] = g(i, 0);
  }
  solve<N>(m, rhs, x);
}

// The judged plant, sampled once: the design's 3-state model, or the
// 5-state plant with the valve (exact ZOH), and the delay.
struct Sampled {
  const params::DesignCheck& d;
  bool valve;
  core::Discrete<5> p5{};
  int delay;
  Sampled(const params::DesignCheck& dc, double ts_s, const LoopPlant& lp)
      : d(dc), valve(lp.valve.dynamic()), delay(lp.delay_ticks) {
    if (valve)
      p5 = core::c2d_zoh(core::valve_plant_matrix(dc.plant, lp.valve),
                         core::valve_plant_input(lp.valve), ts_s);
  }
  // The plant's states [x1 x2 x3] per volt of command at z, delay included.
  void states(cd z, cd (&x)[3]) const {
    if (valve) {
      cd x5[5];
      resolvent<5>(p5.phi, p5.gamma, z, x5);
      for (int i = 0; i < 3; ++i) x[i] = x5[i];
    } else {
      resolvent<3>(d.tables.phi, d.tables.gamma, z, x);
    }
    const cd dz = delay > 0 ? std::pow(z, -delay) : cd(1.0);
    for (cd& v : x) v *= dz;
  }
  // Plant P(z): metres per volt of command.
  cd plant(cd z) const {
    cd x[3];
    states(z, x);
    return x[0];
  }
};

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
  resolvent<3>(f, g, z, xbar);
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

cd return_ratio(const Sampled& s, double w, double ts_s) {
  const cd z = at(w, ts_s);
  const params::DesignCheck& d = s.d;
  if (d.config.estimator == core::Estimator::kMeasured) {
    // u = -(K + Kp C) x: L = (K + Kp C) x(z) per volt.
    cd x[3];
    s.states(z, x);
    const double kp = static_cast<double>(d.config.kp_v_per_m);
    return (d.k_used(0, 0) + kp) * x[0] + d.k_used(0, 1) * x[1] + d.k_used(0, 2) * x[2];
  }
  return -controller_tf(d, z, ts_s) * s.plant(z);
}

cd noise_tf(const Sampled& s, double w, double ts_s) {
  const cd z = at(w, ts_s);
  const params::DesignCheck& d = s.d;
  const cd l = return_ratio(s, w, ts_s);
  // Noise enters where y does: through the whole controller, or for the
  // measured estimator through the Kp and K1 position terms only.
  const cd c_noise = d.config.estimator == core::Estimator::kMeasured
                         ? cd(-(static_cast<double>(d.config.kp_v_per_m) + d.k_used(0, 0)))
                         : controller_tf(d, z, ts_s);
  return c_noise / (1.0 + l);
}

}  // namespace

cd loop_return_ratio(const params::DesignCheck& d, double w, double ts_s, const LoopPlant& lp) {
  return return_ratio(Sampled(d, ts_s, lp), w, ts_s);
}

cd noise_to_valve(const params::DesignCheck& d, double w, double ts_s, const LoopPlant& lp) {
  return noise_tf(Sampled(d, ts_s, lp), w, ts_s);
}

LoopMargins loop_margins(const params::DesignCheck& d, double ts_s, const LoopPlant& lp) {
  const Sampled sp(d, ts_s, lp);
  return sweep_margins([&](double w) { return return_ratio(sp, w, ts_s); }, ts_s);
}

LoopMargins sweep_margins(const std::function<cd(double)>& return_ratio_at, double ts_s) {
  const auto rr = [&](double w) { return return_ratio_at(w); };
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
  const auto mag_minus_1 = [&](double w) { return std::abs(rr(w)) - 1.0; };
  const auto imag = [&](double w) { return rr(w).imag(); };
  cd prev = rr(w_at(0));
  for (int i = 1; i < n; ++i) {
    const double wa = w_at(i - 1), wb = w_at(i);
    const cd cur = rr(wb);
    if ((std::abs(prev) - 1.0 < 0) != (std::abs(cur) - 1.0 < 0)) {
      const double wc = refine(mag_minus_1, wa, wb);
      double pm = 180.0 + std::arg(rr(wc)) * 180.0 / kPi;
      if (pm > 180.0) pm -= 360.0;
      if (!m.has_phase_margin || std::fabs(pm) < std::fabs(m.phase_margin_deg)) {
        m.has_phase_margin = true;
        m.phase_margin_deg = pm;
        m.gain_crossover_rad_s = wc;
      }
    }
    if ((prev.imag() < 0) != (cur.imag() < 0) && (prev.real() < 0 || cur.real() < 0)) {
      const double wp = refine(imag, wa, wb);
      const cd lp = rr(wp);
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
  const cd ln = rr(kPi / ts_s);
  if (ln.real() < 0 && std::abs(ln) < 1.0 && (!m.has_gain_margin || 1.0 / std::abs(ln) < m.gain_margin)) {
    m.has_gain_margin = true;
    m.gain_margin = 1.0 / std::abs(ln);
    m.phase_crossover_rad_s = kPi / ts_s;
  }
  return m;
}

NoiseGain noise_gain(const params::DesignCheck& d, double ts_s, const LoopPlant& lp) {
  const Sampled sp(d, ts_s, lp);
  const int n = 20000;
  double su = 0.0, sy = 0.0;
  for (int i = 0; i <= n; ++i) {
    // Midpoint-shifted grid: theta = 0 is the integrator's pole for the
    // position transfer, so sample (i + 0.5)/n of the band instead.
    if (i == n) break;
    const double theta = kPi * (static_cast<double>(i) + 0.5) / n;
    const double w = theta / ts_s;
    const cd tu = noise_tf(sp, w, ts_s);
    const cd ty = sp.plant(at(w, ts_s)) * tu;
    su += std::norm(tu);
    sy += std::norm(ty);
  }
  // (1/pi) int_0^pi |T|^2 d theta by the midpoint rule: mean of |T|^2.
  return {std::sqrt(su / n), std::sqrt(sy / n)};
}

std::vector<cd> closed_loop_poles(const params::DesignCheck& d, double ts_s, const LoopPlant& lp) {
  // State [plant x (5: the valve's two are zero rows without one), the
  // delayed command (1), controller (3)]; u = U s is the controller's output.
  constexpr int kN = 9, kU = 5, kC = 6;
  const Sampled sp(d, ts_s, lp);
  const core::DesignTables& t = d.tables;
  const auto& k = d.k_used;
  const double kp = static_cast<double>(d.config.kp_v_per_m);
  core::Mat<double, kN, kN> m{};
  core::Vec<double, kN> gp{};  // where the applied command enters the plant
  for (int i = 0; i < (sp.valve ? 5 : 3); ++i) {
    for (int j = 0; j < (sp.valve ? 5 : 3); ++j) m(i, j) = sp.valve ? sp.p5.phi(i, j) : t.phi(i, j);
    gp(i, 0) = sp.valve ? sp.p5.gamma(i, 0) : t.gamma(i, 0);
  }
  core::RowVec<double, kN> u{};
  switch (d.config.estimator) {
    case core::Estimator::kMeasured:
      u(0, 0) = -(kp + k(0, 0));
      u(0, 1) = -k(0, 1);
      u(0, 2) = -k(0, 2);
      break;
    case core::Estimator::kObserver: {
      // xbar' = [Phi (I - L C) + Gamma H] xbar + [Phi L + Gamma D] y,
      // u = H xbar + D y, H = -K (I - L C), D = -Kp - K L.
      const core::Mat<double, 3, 3> ilc = core::identity<double, 3>() - t.ld * t.c;
      const core::RowVec<double, 3> h = -1.0 * (k * ilc);
      const double dy = -kp - (k * t.ld)(0, 0);
      const core::Mat<double, 3, 3> f = t.phi * ilc + t.gamma * h;
      const core::Vec<double, 3> g = t.phi * t.ld + dy * t.gamma;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m(kC + i, kC + j) = f(i, j);
        m(kC + i, 0) = g(i, 0);
        u(0, kC + i) = h(0, i);
      }
      u(0, 0) = dy;
      break;
    }
    case core::Estimator::kDifferentiator: {
      // z1' = (1-b) z1 + b y; z2' = (1-b) z2 - b h z1 + b h y (h = b/Ts),
      // u = cx y + cz1 z1 + cz2 z2 (as params::differentiator_loop).
      const double b = 1.0 - core::filter_pole(static_cast<double>(d.config.pf_rad_s), ts_s);
      const double h = b / ts_s;
      m(kC, kC) = 1.0 - b;
      m(kC, 0) = b;
      m(kC + 1, kC + 1) = 1.0 - b;
      m(kC + 1, kC) = -b * h;
      m(kC + 1, 0) = b * h;
      u(0, 0) = -(kp + k(0, 0)) - k(0, 1) * h - k(0, 2) * h * h;
      u(0, kC) = k(0, 1) * h + k(0, 2) * h * h;
      u(0, kC + 1) = k(0, 2) * h;
      break;
    }
  }
  // The plant is driven by u now, or by the command held from the last tick.
  for (int i = 0; i < kU; ++i)
    for (int j = 0; j < kN; ++j) {
      if (sp.delay > 0) {
        if (j == kU) m(i, j) += gp(i, 0);
      } else {
        m(i, j) += gp(i, 0) * u(0, j);
      }
    }
  if (sp.delay > 0)
    for (int j = 0; j < kN; ++j) m(kU, j) = u(0, j);
  return eigenvalues(m);
}

}  // namespace aquaservo::plant_sim
