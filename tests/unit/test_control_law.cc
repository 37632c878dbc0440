// The control law of section 4 against its formula, term by term, on a
// moving axis: u = sat(Kp (r - y) - K xh) for the paper's step and, while
// following a reference, u = sat(Kp (r - y) - K (xh - xr) + u_ff), with xh
// the estimate the step returns (the one that produced u), K, Kp and the
// feedforward gains from make_step_gains(). Every estimator. Written to kill
// the mutation survivors of controller.h (docs/mutation.md): K1 is 0 in the
// paper's design and the other tests compare commands at rest, where
// xh2 = xh3 = 0, so a wrong sign or index there went unseen.
#include <cmath>
#include <cstdint>
#include <initializer_list>

#include "aquaservo/core/controller.h"
#include "check.h"

using namespace aquaservo::core;

namespace {

float sat(float x, float limit) { return x > limit ? limit : (x < -limit ? -limit : x); }

void check_estimator(Estimator e) {
  ControllerConfig cfg;
  cfg.estimator = e;
  const StepGains<float> g = make_step_gains<float>(cfg);
  Controller<float> c(cfg, g);
  c.set_setpoint(0.28f);
  int moving = 0;
  for (int k = 0; k < 200; ++k) {
    // A piston accelerating away from the setpoint: position, speed and
    // acceleration all nonzero, so every term of K xh counts.
    const float t = 1e-3f * static_cast<float>(k);
    const Measurement<float> m{0.2795f + 0.0005f * t * t, 0.001f * t, 0.001f};
    const bool follow = k >= 100;
    const Reference<float> ref{0.2796f + 0.0002f * t, 0.0002f, 0.0001f, 0.0f};
    const Command<float> u = follow ? c.step(m, ref) : c.step(m);
    const auto& x = u.estimate;
    float want;
    if (follow) {
      const float fb = g.k(0, 0) * (x(0, 0) - ref.position_m) + g.k(0, 1) * (x(1, 0) - ref.velocity_mps) +
                       g.k(0, 2) * (x(2, 0) - ref.accel_mps2);
      want = sat(g.kp_v_per_m * (ref.position_m - m.position_m) - fb + feedforward_v(g.feedforward, ref), g.limit_v);
    } else {
      const float fb = g.k(0, 0) * x(0, 0) + g.k(0, 1) * x(1, 0) + g.k(0, 2) * x(2, 0);
      want = sat(g.kp_v_per_m * (0.28f - m.position_m) - fb, g.limit_v);
    }
    CHECK(u.valve_v == want);
    if (std::fabs(want) < g.limit_v && std::fabs(x(1, 0)) > 1e-5f) ++moving;
  }
  CHECK(moving > 50);  // the law was checked unsaturated with the axis moving
}

}  // namespace

int main() {
  for (Estimator e : {Estimator::kObserver, Estimator::kDifferentiator, Estimator::kMeasured}) check_estimator(e);
  return aquaservo::test::finish("test_control_law");
}
