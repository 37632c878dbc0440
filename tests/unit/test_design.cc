// Design math against the paper's printed numbers (eq. 4, 8, 9, 13, 14),
// section 6's eigenvalues, and the discrete design against its definition.
#include <cmath>
#include <complex>

#include "aquaservo/core/controller.h"
#include "aquaservo/core/gains.h"
#include "aquaservo/plant_sim/analysis.h"
#include "check.h"

using namespace aquaservo;

namespace {

// The firmware's tables are compile-time constants.
static_assert(core::kDesign.ok);
static_assert(core::kDesign.k(0, 1) < -7.40 && core::kDesign.k(0, 1) > -7.41);

void check_poles(const std::vector<std::complex<double>>& got,
                 const std::vector<std::complex<double>>& want, double tol) {
  CHECK(got.size() == want.size());
  for (const auto& w : want) {
    double best = INFINITY;
    for (const auto& g : got) best = std::fmin(best, std::abs(g - w));
    CHECK_NEAR(best, 0.0, tol);
  }
}

void test_paper_matrices() {
  const auto& d = core::kDesign;
  // eq. (4)
  const double m[3][3] = {{0, 0, 324}, {0, 324, -11664}, {324, -11664, -10077696}};
  // eq. (8)
  const double phi[3][3] = {{0, -2400, 364}, {0, -11793600, -15504}, {0, 502329600, -11235456}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      CHECK_NEAR(d.ctrb(r, c), m[r][c], 1e-9 * std::fabs(m[r][c]) + 1e-12);
      CHECK_NEAR(d.phi_a(r, c), phi[r][c], 1e-9 * std::fabs(phi[r][c]) + 1e-9);
      CHECK_NEAR(d.obsv(r, c), r == c ? 1.0 : 0.0, 0.0);  // eq. (13)
    }
  CHECK(core::rank(d.ctrb) == 3);
  CHECK(core::rank(d.obsv) == 3);
  // eq. (9), printed to 4 decimals
  CHECK_NEAR(d.k(0, 0), 0.0, 1e-4);
  CHECK_NEAR(d.k(0, 1), -7.4074, 1e-4);
  CHECK_NEAR(d.k(0, 2), 1.1235, 1e-4);
  // eq. (14)
  CHECK_REL(d.ke(0, 0), 2064.0, 1e-9);
  CHECK_REL(d.ke(1, 0), 1353296.0, 1e-9);
  CHECK_REL(d.ke(2, 0), 220407744.0, 1e-9);
  // A rank-deficient matrix is seen as such.
  core::Mat<double, 3, 3> singular = d.ctrb;
  for (int c = 0; c < 3; ++c) singular(2, c) = 2.0 * singular(1, c);
  CHECK(core::rank(singular) == 2);
  CHECK(!core::inverse(singular).ok);
}

void test_continuous_poles() {
  const auto& d = core::kDesign;
  check_poles(plant_sim::eigenvalues(d.a - d.b * d.k), {0.0, -100.0, -300.0}, 1e-6);
  check_poles(plant_sim::eigenvalues(d.a - d.ke * d.c), {-600.0, -700.0, -800.0}, 1e-6);
}

void test_section6_eigenvalues() {
  const auto& d = core::kDesign;
  using c = std::complex<double>;
  check_poles(plant_sim::eigenvalues(plant_sim::filter_loop_matrix(d, 100.0)),
              {c(0, 0), c(0.96, 207.59), c(0.96, -207.59), c(-203.76, 0), c(-34.16, 0)}, 0.005);
  check_poles(plant_sim::eigenvalues(plant_sim::filter_loop_matrix(d, 30.0)),
              {c(0, 0), c(-14.24, 180.30), c(-14.24, -180.30), c(-51.48, 0), c(-16.03, 0)}, 0.005);
}

void test_exp_and_zoh() {
  for (double x = -20.0; x <= 20.0; x += 0.37)
    CHECK_REL(core::exp_scalar(x), std::exp(x), 2e-15);
  // eig(Phi) = e^(lambda Ts) for lambda = 0, -18 +/- j sqrt(32400 - 324).
  const double ts = core::kControlPeriodS, wd = std::sqrt(32400.0 - 324.0);
  using c = std::complex<double>;
  check_poles(plant_sim::eigenvalues(core::kDesign.phi),
              {c(1, 0), std::exp(c(-18.0, wd) * ts), std::exp(c(-18.0, -wd) * ts)}, 1e-12);
  // Gamma is the state after one period of u = 1 V from rest: the analytic
  // step response y(t) = Kqa [t - 2z/w + e^(-z w t)(2z/w cos wd t + (2z^2-1)/wd sin wd t)].
  const double z = 0.1, w = 180.0, k = 0.01, e = std::exp(-z * w * ts);
  const double y = k * (ts - 2 * z / w + e * (2 * z / w * std::cos(wd * ts) +
                                              (2 * z * z - 1) / wd * std::sin(wd * ts)));
  CHECK_REL(core::kDesign.gamma(0, 0), y, 1e-9);
  // Phi's first column is exactly [1, 0, 0] for any plant (the observer's
  // prediction skips it): checked over a spread of parameters.
  for (double s : {0.5, 0.8, 1.2, 2.0}) {
    const core::PlantParams p{0.01 * s, 180.0 / s, 0.1 * s};
    const auto zoh = core::c2d_zoh(core::system_matrix(p), core::input_matrix(p), ts);
    CHECK(zoh.phi(0, 0) == 1.0 && zoh.phi(1, 0) == 0.0 && zoh.phi(2, 0) == 0.0);
  }
}

void test_discrete_design() {
  const auto& d = core::kDesign;
  const double ts = core::kControlPeriodS;
  check_poles(plant_sim::eigenvalues(d.phi - d.gamma * d.kd),
              {1.0, std::exp(-100.0 * ts), std::exp(-300.0 * ts)}, 1e-9);
  check_poles(plant_sim::eigenvalues(d.phi - d.ld * (d.c * d.phi)),
              {std::exp(-600.0 * ts), std::exp(-700.0 * ts), std::exp(-800.0 * ts)}, 1e-9);
}

void test_float_gains_are_rounded_design() {
  core::ControllerConfig cfg;
  const auto g = core::make_step_gains<float>(cfg);
  for (int i = 0; i < 3; ++i) {
    CHECK(g.k(0, i) == static_cast<float>(core::kDesign.k(0, i)));
    CHECK(g.observer.l(i, 0) == static_cast<float>(core::kDesign.ld(i, 0)));
  }
  cfg.design = core::Design::kDiscrete;
  CHECK(core::make_step_gains<float>(cfg).k(0, 1) == static_cast<float>(core::kDesign.kd(0, 1)));
  CHECK(g.differentiator.b == static_cast<float>(1.0 - std::exp(-30.0 * 1e-3)));
}

}  // namespace

int main() {
  test_paper_matrices();
  test_continuous_poles();
  test_section6_eigenvalues();
  test_exp_and_zoh();
  test_discrete_design();
  test_float_gains_are_rounded_design();
  return test::finish("test_design");
}
