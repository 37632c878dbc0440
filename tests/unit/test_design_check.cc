// The design check (params/design_check.h) and its eigenvalue code
// (core/roots.h) against independent computations: the host's Aberth root
// finder, the exact images z = e^(s Ts) of placed poles, a closed loop at
// the computed gain margin (on the unit circle), the noise gain against a
// time-domain impulse response, and every refusal.
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "aquaservo/core/noise_gain.h"
#include "aquaservo/params/design_check.h"
#include "aquaservo/plant_sim/analysis.h"
#include "aquaservo/plant_sim/loop_margins.h"
#include "check.h"

using namespace aquaservo;
using cd = std::complex<double>;

namespace {

constexpr double kTs = core::kControlPeriodS;

// The defaults are accepted at compile time: the target's boot path runs
// the same function.
constexpr params::DesignCheck kChecked = params::check_design(params::kDefaults);
static_assert(kChecked.ok());

template <std::size_t N>
std::vector<cd> sorted(const core::Roots<N>& r) {
  std::vector<cd> v;
  for (const auto& z : r.z) v.emplace_back(z.re, z.im);
  std::sort(v.begin(), v.end(), [](cd a, cd b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return v;
}

// core::eig against plant_sim::eigenvalues (Aberth + Newton, libm) on the
// design's matrices and on pseudo-random 4x4 matrices.
void test_roots_against_host() {
  const auto& d = kChecked.tables;
  // Each root of a has a partner in b (order may differ between conjugates).
  const auto check = [](const std::vector<cd>& a, const std::vector<cd>& b) {
    CHECK(a.size() == b.size());
    for (const cd& x : a) {
      double best = 1e300;
      for (const cd& y : b) best = std::min(best, std::abs(x - y));
      CHECK_NEAR(best, 0.0, 1e-9 * (1.0 + std::abs(x)));
    }
  };
  check(sorted(core::eig(d.a)), plant_sim::eigenvalues(d.a));
  check(sorted(core::eig(d.phi)), plant_sim::eigenvalues(d.phi));
  std::uint64_t s = 12345;  // seed, fixed
  for (int trial = 0; trial < 200; ++trial) {
    core::Mat<double, 4, 4> m{};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        m(i, j) = static_cast<double>(s >> 11) / 9007199254740992.0 * 2.0 - 1.0;
      }
    const auto r = core::eig(m);
    CHECK(r.converged);
    // Every root makes det(zI - M) vanish: compare with the host's roots.
    check(sorted(r), plant_sim::eigenvalues(m));
  }
}

// The defaults reproduce docs/design.md: continuous loop -43.9 +/- 25.8j,
// -312.2; the discrete observer at e^(-600 Ts), e^(-700 Ts), e^(-800 Ts).
void test_default_poles() {
  const auto s = sorted(kChecked.loop_s);
  CHECK_NEAR(s[0].real(), -43.88786, 1e-4);
  CHECK_NEAR(std::fabs(s[0].imag()), 25.84849, 1e-4);
  CHECK_NEAR(s[2].real(), -312.22428, 1e-4);
  const auto z = sorted(kChecked.observer_z);
  CHECK_NEAR(z[0].real(), std::exp(-0.6), 1e-12);
  CHECK_NEAR(z[1].real(), std::exp(-0.7), 1e-12);
  CHECK_NEAR(z[2].real(), std::exp(-0.8), 1e-12);
  // The discrete Kd design places exactly e^(mu Ts) (with Kp = 0 there).
  params::ParamSet p = params::kDefaults;
  p.design_feedback = 1;
  const auto c = params::check_design(p);
  CHECK(c.ok());
  const auto zk = sorted(core::eig(c.tables.phi - c.tables.gamma * c.tables.kd));
  CHECK_NEAR(zk[0].real(), 1.0, 1e-9);
  CHECK_NEAR(zk[1].real(), std::exp(-0.1), 1e-9);
  CHECK_NEAR(zk[2].real(), std::exp(-0.3), 1e-9);
}

// Every refusal, each with a parameter set built to trigger it.
void test_refusals() {
  using C = params::DesignCode;
  const auto code = [](auto mutate) {
    params::ParamSet p = params::kDefaults;
    mutate(p);
    return params::check_design(p).code;
  };
  CHECK(code([](auto& p) { p.plant_wn_rad_s = 5.0; }) == C::kInvalidSet);
  CHECK(code([](auto& p) { p.design_observer_pole2_rad_s = -3200.0; }) == C::kPoleBeyondNyquist);
  CHECK(code([](auto& p) { p.design_feedback_pole1_rad_s = -3141.6; }) == C::kPoleBeyondNyquist);
  CHECK(code([](auto& p) { p.design_feedback_pole1_rad_s = -3141.0; }) != C::kPoleBeyondNyquist);
  // Observer pole at s = 0 maps to z = 1: not asymptotically stable.
  CHECK(code([](auto& p) { p.design_observer_pole1_rad_s = 0.0; }) == C::kObserverUnstable);
  // The paper's continuous K for poles near Nyquist, sampled at 1 kHz.
  CHECK(code([](auto& p) {
          p.design_feedback_pole1_rad_s = -2000.0;
          p.design_feedback_pole2_rad_s = -2500.0;
          p.design_feedback_pole3_rad_s = -3000.0;
        }) == C::kLoopUnstable);
  // ... which the discrete design places exactly.
  CHECK(code([](auto& p) {
          p.design_feedback_pole1_rad_s = -2000.0;
          p.design_feedback_pole2_rad_s = -2500.0;
          p.design_feedback_pole3_rad_s = -3000.0;
          p.design_feedback = 1;
        }) == C::kOk);
  // A plant 100x more sensitive than designed for, Kp given as the paper's.
  CHECK(code([](auto& p) {
          p.plant_kqa_m_per_s_per_v = 1.0;
          p.design_kp_v_per_m = 2500.0;
        }) == C::kLoopUnstable);
  // With Kp left to its default it is 2500 x 0.01 / 1 = 25 V/m: accepted.
  CHECK(code([](auto& p) { p.plant_kqa_m_per_s_per_v = 1.0; }) == C::kOk);
  CHECK(params::check_design([] {
          params::ParamSet p = params::kDefaults;
          p.plant_kqa_m_per_s_per_v = 1.0;
          return p;
        }()).resolved.kp_v_per_m == 25.0);
  // A default Kp beyond the loop's 30000 V/m: Kqa 1e-4 (x 1/100) and wn
  // 360 (lambda = 2; Kp = 2500 x 100 x 2 = 5e5 V/m).
  CHECK(code([](auto& p) {
          p.plant_kqa_m_per_s_per_v = 1e-4;
          p.plant_wn_rad_s = 360.0;
        }) == C::kKpOutOfRange);
  // Section 6: p_f = 100 rad/s is unstable (paper, eigenvalues 0.96 +/- 207.59j).
  CHECK(code([](auto& p) {
          p.design_estimator = 2;
          p.design_differentiator_bandwidth_rad_s = 100.0;
        }) == C::kDifferentiatorUnstable);
  // Section 6 at p_f = 30 rad/s is stable, but its slowest pole is at
  // |z| = 0.998205 (-1.797 rad/s = 0.010 wn): refused as too slow for the
  // plant (limit 0.05 wn); accepted with the limit at 0.
  CHECK(code([](auto& p) { p.design_estimator = 2; }) == C::kDominantTooSlow);
  CHECK(code([](auto& p) {
          p.design_estimator = 2;
          p.check_min_dominant_per_wn = 0.0;
        }) == C::kOk);
  // The limit is |z|^2 > e^(-2 f wn Ts): the paper's observer loop's slowest
  // pole, -41.50 rad/s (|z| = 0.959350), passes f = 0.23 and fails f = 0.231.
  CHECK(code([](auto& p) { p.check_min_dominant_per_wn = 0.23; }) == C::kOk);
  CHECK(code([](auto& p) { p.check_min_dominant_per_wn = 0.231; }) == C::kDominantTooSlow);
  // The measured estimator ignores an unusable observer.
  CHECK(code([](auto& p) {
          p.design_estimator = 0;
          p.design_observer_pole1_rad_s = 0.0;
        }) == C::kOk);
}

// The 6-state loop (plant, observer prediction) with the plant's input
// scaled by g while the observer sees the controller's own command.
core::Mat<double, 6, 6> observer_loop(const params::DesignCheck& c, double g) {
  const auto& t = c.tables;
  const double kp = c.config.kp_v_per_m;
  const auto ilc = core::identity<double, 3>() - t.ld * t.c;
  // u_c = ux x + ub xbar
  const auto kl = c.k_used * t.ld;  // 1x1
  core::RowVec<double, 3> ux{}, ub = -1.0 * (c.k_used * ilc);
  ux(0, 0) = -kp - kl(0, 0);
  core::Mat<double, 6, 6> m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      m(i, j) = t.phi(i, j) + g * t.gamma(i, 0) * ux(0, j);
      m(i, j + 3) = g * t.gamma(i, 0) * ub(0, j);
      // xbar' = Phi xh + Gamma u_c, xh = (I - L C) xbar + L C x
      double phl = 0.0, phi_ilc = 0.0;
      for (int k = 0; k < 3; ++k) {
        phl += t.phi(i, k) * t.ld(k, 0) * t.c(0, j);
        phi_ilc += t.phi(i, k) * ilc(k, j);
      }
      m(i + 3, j) = phl + t.gamma(i, 0) * ux(0, j);
      m(i + 3, j + 3) = phi_ilc + t.gamma(i, 0) * ub(0, j);
    }
  return m;
}

double radius(const std::vector<cd>& p) {
  double r = 0.0;
  for (const auto& z : p) r = std::max(r, std::abs(z));
  return r;
}

// At the computed gain margin the loop sits on the unit circle; a little
// below it is stable, a little above not. And |L| = 1 at the phase margin.
void test_margins() {
  for (int est : {0, 1, 2}) {
    params::ParamSet p = params::kDefaults;
    p.design_estimator = static_cast<std::uint8_t>(est);
    p.check_min_dominant_per_wn = 0.0;  // section 6 at p_f = 30 is slow (above)
    const auto c = params::check_design(p);
    CHECK(c.ok());
    const auto m = plant_sim::loop_margins(c, kTs);
    CHECK(m.has_gain_margin && m.has_phase_margin);
    CHECK(m.gain_margin > 1.0 && m.phase_margin_deg > 0.0);
    CHECK_NEAR(std::abs(plant_sim::loop_return_ratio(c, m.gain_crossover_rad_s, kTs)), 1.0, 1e-9);
    const auto radius_at = [&](double g) {
      if (est == 1) return radius(plant_sim::eigenvalues(observer_loop(c, g)));
      if (est == 0) {
        core::RowVec<double, 3> kpc{};
        kpc(0, 0) = c.config.kp_v_per_m;
        return radius(plant_sim::eigenvalues(c.tables.phi - (g * c.tables.gamma) * (c.k_used + kpc)));
      }
      // Differentiator: scale the plant input of the 5-state loop.
      auto m5 = params::differentiator_loop(c.tables, c.k_used, c.config.kp_v_per_m,
                                            c.config.pf_rad_s, kTs);
      for (int i = 0; i < 3; ++i) {
        m5(i, 0) = c.tables.phi(i, 0) + g * (m5(i, 0) - c.tables.phi(i, 0));
        m5(i, 3) *= g;
        m5(i, 4) *= g;
      }
      return radius(plant_sim::eigenvalues(m5));
    };
    CHECK_NEAR(radius_at(1.0), std::sqrt(est == 2 ? core::max_norm2(c.differentiator_z)
                                                  : std::max(core::max_norm2(c.loop_z),
                                                             est == 1 ? core::max_norm2(c.observer_z) : 0.0)),
               1e-9);
    std::printf("estimator %d: radius at GM %.9f\n", est, radius_at(m.gain_margin));
    CHECK_NEAR(radius_at(m.gain_margin), 1.0, 1e-6);
    CHECK(radius_at(m.gain_margin * 0.99) < 1.0);
    CHECK(radius_at(m.gain_margin * 1.01) > 1.0);
    std::printf("estimator %d: GM %.4f at %.3f rad/s, PM %.2f deg at %.3f rad/s\n", est,
                m.gain_margin, m.phase_crossover_rad_s, m.phase_margin_deg, m.gain_crossover_rad_s);
  }
}

// The noise gain against the closed loop's impulse response from position
// noise to the valve command (Parseval: sum of squares = mean |T|^2).
void test_noise_gain() {
  const auto& c = kChecked;
  const auto& t = c.tables;
  const double kp = c.config.kp_v_per_m;
  core::Vec<double, 3> x{}, xbar{};
  double sum_u2 = 0.0, sum_x2 = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double y = x(0, 0) + (k == 0 ? 1.0 : 0.0);
    core::Vec<double, 3> xh = xbar + (y - xbar(0, 0)) * t.ld;
    const double u = -kp * y - (c.k_used * xh)(0, 0);
    sum_u2 += u * u;
    sum_x2 += x(0, 0) * x(0, 0);
    x = t.phi * x + u * t.gamma;
    xbar = t.phi * xh + u * t.gamma;
  }
  const auto g = plant_sim::noise_gain(c, kTs);
  CHECK_REL(g.valve_v_per_m, std::sqrt(sum_u2), 1e-4);
  // ... and against core::noise_gain (issue 7's time-domain analysis).
  CHECK_REL(g.valve_v_per_m, core::noise_gain(t.phi, t.gamma, c.k_used, kp, t.ld).rms_v_per_m, 1e-4);
  CHECK_REL(g.position_m_per_m, std::sqrt(sum_x2), 1e-3);
  std::printf("noise gain %.6g V/m (impulse response %.6g), position %.6g (%.6g)\n",
              g.valve_v_per_m, std::sqrt(sum_u2), g.position_m_per_m, std::sqrt(sum_x2));
}

}  // namespace

int main() {
  test_roots_against_host();
  test_default_poles();
  test_refusals();
  test_margins();
  test_noise_gain();
  return aquaservo::test::finish("test_design_check");
}
