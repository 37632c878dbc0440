// The plant simulator against the analytic solution of eq. (1) under a
// constant input, and its steady velocity Kqa u.
#include <cmath>

#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/plant.h"
#include "check.h"

using namespace aquaservo;

namespace {

// Closed form of eq. (1) for u = const from rest at y0:
// y = y0 + Kqa u [t - 2z/w + e^(-z w t)((2z/w) cos wd t + ((2z^2 - 1)/wd) sin wd t)].
double analytic_position(const core::PlantParams& p, double u, double y0, double t) {
  const double z = p.delta, w = p.wn_rad_s, wd = w * std::sqrt(1 - z * z);
  const double e = std::exp(-z * w * t);
  return y0 + p.kqa_mps_per_v * u *
                  (t - 2 * z / w + e * (2 * z / w * std::cos(wd * t) +
                                        (2 * z * z - 1) / wd * std::sin(wd * t)));
}

void test_constant_input(const core::PlantParams& p, double u) {
  plant_sim::Plant plant(p, core::kControlPeriodS);
  plant.reset_at_rest(0.25);
  double worst = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    plant.advance(u);
    worst = std::fmax(worst, std::fabs(plant.position_m() -
                                       analytic_position(p, u, 0.25, k * core::kControlPeriodS)));
  }
  CHECK_NEAR(worst, 0.0, 1e-12);  // 2000 exact ZOH steps vs the closed form
  // After 2 s (36 time constants of the e^(-delta wn t) envelope) the speed is Kqa u.
  CHECK_REL(plant.state()(1, 0), p.kqa_mps_per_v * u, 1e-9);
  CHECK_NEAR(plant.state()(2, 0), 0.0, 1e-9);
}

void test_substeps_agree() {
  plant_sim::Plant one(core::kNominalPlant, core::kControlPeriodS, 1);
  plant_sim::Plant ten(core::kNominalPlant, core::kControlPeriodS, 10);
  one.reset_at_rest(0.25);
  ten.reset_at_rest(0.25);
  for (int k = 0; k < 300; ++k) {
    const double u = (k % 50) < 25 ? 10.0 : -7.0;
    one.advance(u);
    ten.advance(u);
  }
  CHECK_NEAR(one.position_m(), ten.position_m(), 1e-12);
}

}  // namespace

int main() {
  test_constant_input(core::kNominalPlant, 1.0);
  test_constant_input(core::kNominalPlant, -10.0);
  test_constant_input(plant_sim::scaled(core::kNominalPlant, {1.2, 0.8, 1.5}), 3.0);
  test_substeps_agree();
  return test::finish("test_plant");
}
