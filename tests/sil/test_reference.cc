// `aquasim run --estimator measured --design paper` against an independent
// reference: the continuous plant integrated by RK4 (100 sub-steps per
// period, double) under the same sampled law u_k = sat(Kp (r - x1) - K x)
// held over [t_k, t_k + Ts). The firmware computes in float; the two agree
// within 1 um in position.
#include <cmath>

#include "aquaservo/core/gains.h"
#include "check.h"
#include "sil_helpers.h"

using namespace aquaservo;

namespace {

struct State {
  double x[3];
};

State derivative(const State& s, double u, const core::DesignTables& d) {
  return {{s.x[1], s.x[2], d.a(2, 1) * s.x[1] + d.a(2, 2) * s.x[2] + d.b(2, 0) * u}};
}

State add(const State& s, const State& k, double h) {
  return {{s.x[0] + h * k.x[0], s.x[1] + h * k.x[1], s.x[2] + h * k.x[2]}};
}

void compare(plant_sim::Scenario sc) {
  const auto& d = core::kDesign;
  const auto trace = test::run_case(sc, [](plant_sim::RunSpec& r) {
    r.controller.estimator = core::Estimator::kMeasured;
    r.controller.design = core::Design::kPaper;
  });
  const double r = static_cast<double>(0.28f), kp = 2500.0;
  State s{{plant_sim::targets(sc).start_m, 0.0, 0.0}};
  const int sub = 100;
  const double h = core::kControlPeriodS / sub;
  double worst = 0.0;
  for (const auto& row : trace.rows) {
    worst = std::fmax(worst, std::fabs(row.x[0] - s.x[0]));
    double u = kp * (r - s.x[0]) - (d.k(0, 0) * s.x[0] + d.k(0, 1) * s.x[1] + d.k(0, 2) * s.x[2]);
    u = std::fmax(-10.0, std::fmin(10.0, u));
    for (int i = 0; i < sub; ++i) {
      const State k1 = derivative(s, u, d);
      const State k2 = derivative(add(s, k1, h / 2), u, d);
      const State k3 = derivative(add(s, k2, h / 2), u, d);
      const State k4 = derivative(add(s, k3, h), u, d);
      for (int j = 0; j < 3; ++j)
        s.x[j] += h / 6 * (k1.x[j] + 2 * k2.x[j] + 2 * k3.x[j] + k4.x[j]);
    }
  }
  CHECK(trace.rows.size() == 601);
  CHECK_NEAR(worst, 0.0, 1e-6);
}

}  // namespace

int main() {
  compare(plant_sim::Scenario::kShort);
  compare(plant_sim::Scenario::kLong);
  return test::finish("test_reference");
}
