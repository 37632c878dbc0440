// Estimators against exact discrete solutions.
#include <cmath>

#include "aquaservo/core/controller.h"
#include "aquaservo/core/gains.h"
#include "check.h"

using namespace aquaservo;

namespace {

// On a ramp y = y0 + v t, a filtered backward difference reads exactly v
// once the filter transient e^(-pf t) has died, and the second stage 0.
void test_differentiator_ramp() {
  core::ControllerConfig cfg;
  cfg.pf_rad_s = 30.0f;
  auto d = core::make_step_gains<float>(cfg).differentiator;
  const float v = 0.05f;  // m/s
  d.reset(0.25f);
  core::Vec<float, 3> x{};
  for (int k = 0; k < 1500; ++k) x = d.update(0.25f + v * static_cast<float>(k) * 1e-3f);
  // 1.5 s = 45 filter time constants; float position ulp 3e-8 m over Ts
  // bounds the velocity error by a few 1e-5 m/s.
  CHECK_NEAR(x(1, 0), v, 2e-4);
  CHECK_NEAR(x(2, 0), 0.0, 2e-2);
  CHECK(x(0, 0) == 0.25f + v * 1499.0f * 1e-3f);
}

// Filter step response: after a position step h the velocity output is
// h (b/Ts)(1-b)^k at tick k, the impulse response of the first stage.
void test_differentiator_step() {
  core::ControllerConfig cfg;
  cfg.pf_rad_s = 100.0f;
  auto d = core::make_step_gains<float>(cfg).differentiator;
  d.reset(0.0f);
  const double b = 1.0 - std::exp(-100.0 * 1e-3);
  for (int k = 0; k < 20; ++k) {
    const auto x = d.update(0.001f);
    CHECK_REL(x(1, 0), 0.001 * b / 1e-3 * std::pow(1.0 - b, k), 1e-5);
  }
}

// With an exact model and u = 0 the prediction error obeys
// eps[k+1] = Phi (I - L C) eps[k]; the float observer follows the double
// recursion to float precision.
void test_observer_error_recursion() {
  core::ControllerConfig cfg;
  auto obs = core::make_step_gains<float>(cfg).observer;
  const auto& d = core::kDesign;
  obs.reset(0.26f);
  core::Vec<double, 3> eps{};
  eps(0, 0) = 0.25 - 0.26;
  core::Mat<double, 3, 3> i_lc = core::identity<double, 3>() - d.ld * d.c;
  for (int k = 0; k < 30; ++k) {
    const auto xh = obs.correct(0.25f);
    const core::Vec<double, 3> err = i_lc * eps;  // x - xh
    CHECK_NEAR(0.25 - xh(0, 0), err(0, 0), 1e-7);
    CHECK_NEAR(-static_cast<double>(xh(1, 0)), err(1, 0), 1e-4 + 1e-5 * std::fabs(err(1, 0)));
    obs.predict(xh, 0.0f);
    eps = d.phi * err;
  }
  // Poles 0.55, 0.50, 0.45 per tick: 30 ms later a 10 mm error is gone.
  CHECK_NEAR(0.25 - obs.correct(0.25f)(0, 0), 0.0, 1e-6);
}

void test_saturation() {
  CHECK(core::saturate(12.0f, 10.0f) == 10.0f);
  CHECK(core::saturate(-12.0f, 10.0f) == -10.0f);
  CHECK(core::saturate(3.5f, 10.0f) == 3.5f);
  CHECK(core::saturate(std::nanf(""), 10.0f) == 0.0f);
}

}  // namespace

int main() {
  test_differentiator_ramp();
  test_differentiator_step();
  test_observer_error_recursion();
  test_saturation();
  return test::finish("test_estimators");
}
