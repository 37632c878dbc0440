// Kalman design (kalman.h) and closed-loop noise gain (noise_gain.h)
// against closed forms and independent computations.
#include <cmath>
#include <complex>

#include "aquaservo/core/controller.h"
#include "aquaservo/core/gains.h"
#include "aquaservo/core/kalman.h"
#include "aquaservo/core/noise_gain.h"
#include "aquaservo/plant_sim/analysis.h"
#include "aquaservo/plant_sim/noise.h"
#include "check.h"

using namespace aquaservo;

namespace {

constexpr double kTs = core::kControlPeriodS;
constexpr core::KalmanNoise kFiveMicron{5e-6, 0.0, core::kDefaultDisturbanceVRtHz};

// A board image gets its gain at compile time.
constexpr core::KalmanGain kCompiled = core::design_kalman(
    core::kDesign.a, core::kDesign.b, core::kDesign.phi, kFiveMicron, kTs);
static_assert(kCompiled.ok, "the nominal Kalman design converges at compile time");

// Random walk x' = x + w, y = x + v: P = (q + sqrt(q^2 + 4 q r)) / 2 solves
// P = P r / (P + r) + q, and L = P / (P + r). States 2 and 3 are decoupled
// (Phi and Qd zero there) and must come out zero.
void test_scalar_random_walk() {
  core::Mat<double, 3, 3> phi{}, qd{};
  phi(0, 0) = 1.0;
  const double q = 2e-12, r = 9e-12;
  qd(0, 0) = q;
  const auto kg = core::kalman_gain(phi, qd, r, kTs);
  const double p = 0.5 * (q + std::sqrt(q * q + 4.0 * q * r));
  CHECK(kg.ok);
  CHECK_REL(kg.p(0, 0), p, 1e-12);
  CHECK_REL(kg.l(0, 0), p / (p + r), 1e-12);
  CHECK_REL(kg.s_m2, p + r, 1e-12);
  CHECK_NEAR(kg.l(1, 0), 0.0, 1e-300);
  CHECK_NEAR(kg.l(2, 0), 0.0, 1e-300);
  CHECK(kg.iterations > 1 && kg.iterations < 30);
}

// Discrete white-noise acceleration model, Phi = [[1, T], [0, 1]],
// Qd = s_w^2 [T^4/4, T^3/2; T^3/2, T^2]: the steady-state alpha-beta gains
// are Kalata's closed form in the tracking index lambda = s_w T^2 / s_v:
// alpha = -(l^2 + 8 l - (l + 4) sqrt(l^2 + 8 l)) / 8,
// beta  =  (l^2 + 4 l - l sqrt(l^2 + 8 l)) / 4,   L = [alpha, beta / T].
void test_alpha_beta_closed_form() {
  for (double lambda : {0.01, 0.3, 2.0}) {
    const double sv = 1e-5, t = kTs;
    const double sw = lambda * sv / (t * t);
    core::Mat<double, 3, 3> phi{}, qd{};
    phi(0, 0) = 1.0;
    phi(0, 1) = t;
    phi(1, 1) = 1.0;
    qd(0, 0) = sw * sw * t * t * t * t / 4.0;
    qd(0, 1) = qd(1, 0) = sw * sw * t * t * t / 2.0;
    qd(1, 1) = sw * sw * t * t;
    const auto kg = core::kalman_gain(phi, qd, sv * sv, t);
    const double rt = std::sqrt(lambda * lambda + 8.0 * lambda);
    const double alpha = -(lambda * lambda + 8.0 * lambda - (lambda + 4.0) * rt) / 8.0;
    const double beta = (lambda * lambda + 4.0 * lambda - lambda * rt) / 4.0;
    CHECK(kg.ok);
    CHECK_REL(kg.l(0, 0), alpha, 1e-9);
    CHECK_REL(kg.l(1, 0), beta / t, 1e-9);
  }
}

// The plant design: against a plain Riccati iteration run to a fixed point
// (an independent algorithm, linear convergence), the DARE residual in SI
// units, the innovation variance, and eig(Phi - L C Phi) by the analysis
// module's root finder inside the unit circle.
void test_plant_design() {
  const auto& d = core::kDesign;
  const auto kg = kCompiled;
  CHECK(kg.ok);
  CHECK(kg.residual < 1e-12);
  CHECK_REL(kg.r_m2, 25e-12, 1e-15);

  core::Mat<double, 3, 3> p = kg.qd;
  core::RowVec<double, 3> c{};
  c(0, 0) = 1.0;
  for (int k = 0; k < 200000; ++k) {
    const double s = p(0, 0) + kg.r_m2;
    core::Vec<double, 3> pc{};
    for (int i = 0; i < 3; ++i) pc(i, 0) = p(i, 0);
    const auto post = p - (1.0 / s) * (pc * core::transpose(pc));
    const auto next = d.phi * post * core::transpose(d.phi) + kg.qd;
    bool same = true;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (std::fabs(next(i, j) - p(i, j)) > 1e-15 * std::fabs(next(i, j))) same = false;
    p = next;
    if (same) break;
  }
  for (int i = 0; i < 3; ++i) {
    CHECK_REL(kg.l(i, 0), p(i, 0) / (p(0, 0) + kg.r_m2), 1e-8);
    for (int j = 0; j < 3; ++j) CHECK_REL(kg.p(i, j), p(i, j), 1e-8);
  }
  CHECK_REL(kg.s_m2, kg.p(0, 0) + kg.r_m2, 1e-15);

  // SI residual of the DARE, relative to each entry's scale sqrt(Pii Pjj).
  core::Vec<double, 3> pc{};
  for (int i = 0; i < 3; ++i) pc(i, 0) = kg.p(i, 0);
  const auto rhs = d.phi * (kg.p - (1.0 / kg.s_m2) * (pc * core::transpose(pc))) *
                       core::transpose(d.phi) + kg.qd;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      CHECK_NEAR(rhs(i, j) - kg.p(i, j), 0.0,
                 1e-10 * std::sqrt(kg.p(i, i) * kg.p(j, j)));

  const auto err = d.phi - kg.l * (c * d.phi);
  CHECK(core::schur_stable(err));
  for (const auto& z : plant_sim::eigenvalues(err)) CHECK(std::abs(z) < 1.0);
  // The paper's gain passes Jury's test too, and a destabilising gain fails it.
  CHECK(core::schur_stable(d.phi - d.ld * (c * d.phi)));
  core::Vec<double, 3> bad = d.ld;
  bad(0, 0) = 2.5;
  CHECK(!core::schur_stable(d.phi - bad * (c * d.phi)));
  for (const auto& z : plant_sim::eigenvalues(d.phi - bad * (c * d.phi)))
    if (std::abs(z) > 1.0) return;  // the root finder agrees: some pole outside
  test::fail(__FILE__, __LINE__, "a pole outside the unit circle for L1 = 2.5");
}

// Van Loan against the series Qd = int e^(As) b qc b^T e^(A^T s) ds by
// 2000-point trapezoid integration of the matrix exponential.
void test_process_noise() {
  const auto& d = core::kDesign;
  const double qc = 1.0;
  const auto qd = core::discrete_process_noise(d.a, d.b, qc, kTs);
  core::Mat<double, 3, 3> sum{};
  const int n = 2000;
  for (int k = 0; k <= n; ++k) {
    const double s = kTs * k / n;
    const auto e = core::mat_exp(s * d.a);
    const auto eb = e * d.b;
    const double w = (k == 0 || k == n) ? 0.5 : 1.0;
    sum = sum + (w * qc * kTs / n) * (eb * core::transpose(eb));
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      CHECK_NEAR(qd(i, j), sum(i, j), 1e-6 * std::sqrt(sum(i, i) * sum(j, j)));
  CHECK_NEAR(qd(0, 1), qd(1, 0), 0.0);
}

// Closed-loop noise gain: the issue's ~1.4e5 V/m for the paper's observer
// (dominated by the same-tick path Kp + K L = 2500 - 7.41*528.3 + 1.123*80379),
// and a Monte-Carlo run of the real step code (Controller<double>) on the
// nominal plant that must give u std = gain * sigma.
double simulated_u_std(const core::ControllerConfig& cfg, double sigma_m) {
  const auto& d = core::kDesign;
  core::Controller<double> ctrl(cfg, core::make_step_gains<double>(cfg));
  plant_sim::GaussianNoise noise(7);
  core::Vec<double, 3> x{};
  x(0, 0) = 0.28;
  double s1 = 0.0, s2 = 0.0;
  const int warm = 2000, n = 100000;
  for (int k = 0; k < warm + n; ++k) {
    const double y = x(0, 0) + sigma_m * noise.normal();
    const double u = ctrl.step({y, 0.0, 0.0}).valve_v;
    if (k >= warm) {
      s1 += u;
      s2 += u * u;
    }
    x = d.phi * x + u * d.gamma;
  }
  const double mean = s1 / n;
  return std::sqrt(s2 / n - mean * mean);
}

void test_noise_gain() {
  const auto& d = core::kDesign;
  const auto poles = core::noise_gain(d.phi, d.gamma, d.k, 2500.0, d.ld);
  CHECK(poles.ok);
  CHECK_REL(poles.rms_v_per_m, 1.4e5, 0.02);
  CHECK_REL(poles.direct_v_per_m, -(2500.0 + (d.k * d.ld)(0, 0)), 1e-15);
  CHECK(poles.peak_v_per_m >= poles.rms_v_per_m);

  const auto kal = core::noise_gain(d.phi, d.gamma, d.k, 2500.0, kCompiled.l);
  CHECK(kal.ok);
  // 5 um of noise: u std <= 0.05 V needs <= 1e4 V/m; the floor is Kp.
  CHECK(kal.rms_v_per_m < 1e4);
  CHECK(kal.rms_v_per_m > 2500.0 * 0.9);
  CHECK(poles.rms_v_per_m / kal.rms_v_per_m > 15.0);

  core::ControllerConfig cfg;
  cfg.setpoint_m = 0.28f;
  CHECK_REL(simulated_u_std(cfg, 5e-6), poles.rms_v_per_m * 5e-6, 0.02);
  cfg.observer_gain = core::ObserverGain::kKalman;
  cfg.design_noise_std_m = 5e-6f;
  CHECK_REL(simulated_u_std(cfg, 5e-6), kal.rms_v_per_m * 5e-6, 0.02);
}

// sqrt_scalar agrees with libm to an ulp over many decades.
void test_sqrt() {
  for (double x = 1e-30; x < 1e30; x *= 3.7) CHECK_REL(core::sqrt_scalar(x), std::sqrt(x), 3e-16);
  CHECK(core::sqrt_scalar(0.0) == 0.0);
  CHECK(core::sqrt_scalar(4.0) == 2.0);
}

// Selection: poles keeps the paper's gain bit for bit; kalman a different
// one; a configuration outside the ranges is refused.
void test_selection_and_validation() {
  core::ControllerConfig cfg;
  const auto g0 = core::make_step_gains<float>(cfg);
  for (int i = 0; i < 3; ++i) CHECK(g0.observer.l(i, 0) == static_cast<float>(core::kDesign.ld(i, 0)));
  cfg.observer_gain = core::ObserverGain::kKalman;
  cfg.design_noise_std_m = 5e-6f;
  CHECK(core::validate(cfg) == core::ConfigError::kOk);
  const auto g1 = core::make_step_gains<float>(cfg);
  CHECK(g1.ok);
  CHECK(g1.observer.l(0, 0) == static_cast<float>(kCompiled.l(0, 0)));
  using E = core::ConfigError;
  auto with = [](auto f) {
    core::ControllerConfig c;
    c.observer_gain = core::ObserverGain::kKalman;
    c.design_noise_std_m = 5e-6f;
    f(c);
    return core::validate(c);
  };
  CHECK(with([](auto& c) { c.design_noise_std_m = 0.0f; }) == E::kDesignNoise);
  CHECK(with([](auto& c) { c.design_noise_std_m = 0.0f; c.design_resolution_m = 1e-6f; }) == E::kOk);
  CHECK(with([](auto& c) { c.design_noise_std_m = NAN; }) == E::kDesignNoise);
  CHECK(with([](auto& c) { c.design_noise_std_m = 0.02f; }) == E::kDesignNoise);
  CHECK(with([](auto& c) { c.design_resolution_m = -1e-6f; }) == E::kDesignNoise);
  CHECK(with([](auto& c) { c.disturbance_v_rt_hz = 0.0f; }) == E::kDisturbance);
  CHECK(with([](auto& c) { c.disturbance_v_rt_hz = 11.0f; }) == E::kDisturbance);
  CHECK(with([](auto& c) { c.observer_gain = static_cast<core::ObserverGain>(2); }) == E::kObserverGain);
  // Pole placement ignores the Kalman fields.
  CHECK(with([](auto& c) { c.observer_gain = core::ObserverGain::kPoles; c.design_noise_std_m = NAN; }) == E::kOk);
  // Every validated corner designs: smallest and largest R and disturbance.
  for (float s : {1e-9f, 1e-6f, 1e-2f})
    for (float w : {1e-6f, 1e-3f, 10.0f}) {
      core::ControllerConfig c;
      c.observer_gain = core::ObserverGain::kKalman;
      c.design_noise_std_m = s;
      c.disturbance_v_rt_hz = w;
      CHECK(core::validate(c) == E::kOk);
      const auto kg = core::design_kalman(core::kDesign.a, core::kDesign.b, core::kDesign.phi,
                                          core::kalman_noise(c), kTs);
      if (!kg.ok) std::fprintf(stderr, "sigma %g w %g: residual %g iterations %d\n", s, w, kg.residual, kg.iterations);
      CHECK(kg.ok);
    }
}

}  // namespace

int main() {
  test_scalar_random_walk();
  test_alpha_beta_closed_form();
  test_plant_design();
  test_process_noise();
  test_noise_gain();
  test_sqrt();
  test_selection_and_validation();
  return test::finish("test_kalman");
}
