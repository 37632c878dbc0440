// Closed-loop behaviour the paper reports, as numbers.
#include <cmath>

#include "check.h"
#include "sil_helpers.h"

using namespace aquaservo;
using plant_sim::RunSpec;
using plant_sim::Scenario;

namespace {

constexpr Scenario kBoth[2] = {Scenario::kShort, Scenario::kLong};
constexpr double kMicron = 1e-6;

double start_of(Scenario s) { return plant_sim::targets(s).start_m; }

// Sections 4-5: full state and observer settle with zero steady-state
// error (below 1 um, under any position sensor's resolution); the valve
// saturates in both, longer for the long step (Figs. 3-4).
void test_full_state_and_observer_settle() {
  double saturation[2][2]{};
  for (int e = 0; e < 2; ++e)
    for (int i = 0; i < 2; ++i) {
      const auto est = e == 0 ? core::Estimator::kMeasured : core::Estimator::kObserver;
      const auto t = test::run_case(kBoth[i], [&](RunSpec& s) { s.controller.estimator = est; });
      const auto sum = plant_sim::summarize(t, start_of(kBoth[i]));
      CHECK(sum.settled);
      CHECK(sum.settling_time_s < 0.35);
      CHECK_NEAR(test::max_tracking_error(t, 0.5, 0.601), 0.0, kMicron);
      saturation[e][i] = sum.saturation_time_s;
    }
  for (int e = 0; e < 2; ++e) {
    CHECK(saturation[e][0] > 0.0);
    CHECK(saturation[e][1] > 10.0 * saturation[e][0]);
  }
}

// Figs. 7-11: observer started at 0.26 m converges, position estimation
// error below 1 um from 30 ms on.
void test_observer_from_wrong_start() {
  for (Scenario s : kBoth) {
    const auto t = test::run_case(s, [](RunSpec& r) {
      r.controller.observer_x0_given = true;
      r.controller.observer_x0_m = 0.26f;
    });
    CHECK(std::fabs(t.rows[0].x[0] - t.rows[0].xh[0]) > 1e-3);  // it really started wrong
    double worst = 0.0;
    for (const auto& row : t.rows)
      if (row.t_s >= 0.030) worst = std::fmax(worst, std::fabs(row.x[0] - row.xh[0]));
    CHECK_NEAR(worst, 0.0, kMicron);
    CHECK(plant_sim::summarize(t, start_of(s)).settled);
  }
}

// Figs. 12-21: with wn +20 % and Kqa +20 % the loop still settles; the Kqa
// error leaves the larger, longer-lasting velocity-estimation error: at
// least twice the wn case's integral, and a bias (> 1 mm/s, 5 % of the
// 0.02 m/s speed mismatch) for as long as the valve stays saturated.
void test_parameter_uncertainty() {
  for (Scenario s : kBoth) {
    const auto wn = test::run_case(s, [](RunSpec& r) { r.scales.wn = 1.2; r.ticks = 1000; });
    const auto kqa = test::run_case(s, [](RunSpec& r) { r.scales.kqa = 1.2; r.ticks = 1000; });
    const auto sw = plant_sim::summarize(wn, start_of(s));
    const auto sk = plant_sim::summarize(kqa, start_of(s));
    CHECK(sw.settled);
    CHECK(sk.settled);
    CHECK_NEAR(test::max_tracking_error(wn, 0.8, 1.001), 0.0, kMicron);
    CHECK_NEAR(test::max_tracking_error(kqa, 0.8, 1.001), 0.0, kMicron);
    CHECK(sk.iae_velocity_est_m >= 2.0 * sw.iae_velocity_est_m);
  }
  const auto kqa = test::run_case(Scenario::kLong, [](RunSpec& r) { r.scales.kqa = 1.2; });
  const auto wn = test::run_case(Scenario::kLong, [](RunSpec& r) { r.scales.wn = 1.2; });
  int saturated = 0;
  for (const auto& row : kqa.rows)
    if (row.t_s > 0.02 && std::fabs(row.u_v) > 9.999) {
      ++saturated;
      CHECK(std::fabs(row.x[1] - row.xh[1]) > 1e-3);
    }
  CHECK(saturated > 150);  // the long step saturates for ~0.23 s
  for (const auto& row : wn.rows)
    // wn's error is a decaying transient: below a tenth of Kqa's bias by 0.2 s.
    if (row.t_s > 0.2 && std::fabs(row.u_v) > 9.999) CHECK(std::fabs(row.x[1] - row.xh[1]) < 2.5e-4);
}

// Section 6 at 1 kHz: p_f = 30 rad/s converges, p_f = 100 rad/s does not
// (the continuous analysis puts two poles at +0.96 +/- 207.59j).
void test_differentiator_bandwidths() {
  for (Scenario s : kBoth) {
    const auto f30 = test::run_case(s, [](RunSpec& r) {
      r.controller.estimator = core::Estimator::kDifferentiator;
      r.controller.pf_rad_s = 30.0f;
      r.ticks = 3000;
    });
    const auto f100 = test::run_case(s, [](RunSpec& r) {
      r.controller.estimator = core::Estimator::kDifferentiator;
      r.controller.pf_rad_s = 100.0f;
      r.ticks = 3000;
    });
    const double step = std::fabs(plant_sim::targets(s).setpoint_m - start_of(s));
    // 30 rad/s: the residual oscillation decays (by > 4x from 1.0-1.5 s to
    // 2.5-3.0 s) and ends inside 0.5 % of the step.
    CHECK(test::max_tracking_error(f30, 2.5, 3.001) < 0.005 * step);
    CHECK(test::peak_to_peak(f30, 2.5, 3.0) < 0.25 * test::peak_to_peak(f30, 1.0, 1.5));
    // 100 rad/s: an oscillation of millimetres that does not decay.
    CHECK(test::peak_to_peak(f100, 2.5, 3.0) > 1e-3);
    CHECK(test::peak_to_peak(f100, 2.5, 3.0) >= 0.9 * test::peak_to_peak(f100, 1.0, 1.5));
    CHECK(!plant_sim::summarize(f100, start_of(s)).settled);
  }
}

// The discrete design also settles without steady-state error.
void test_discrete_design_settles() {
  for (Scenario s : kBoth) {
    const auto t = test::run_case(s, [](RunSpec& r) { r.controller.design = core::Design::kDiscrete; });
    CHECK(plant_sim::summarize(t, start_of(s)).settled);
    CHECK_NEAR(test::max_tracking_error(t, 0.5, 0.601), 0.0, kMicron);
  }
}

}  // namespace

int main() {
  test_full_state_and_observer_settle();
  test_observer_from_wrong_start();
  test_parameter_uncertainty();
  test_differentiator_bandwidths();
  test_discrete_design_settles();
  return test::finish("test_closed_loop");
}
