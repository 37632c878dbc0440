// Issue 20: the motion generator over the fixed-point scalar (tick_plan.h)
// against the same generator over double, on the unpaced integer path and
// on the paced (time-scaled) path a lagging axis forces. Both evaluate the
// same float plan with the same operations in the same order, so they
// differ only by the rounding of each: at most 1e-9 m of reference
// position, 1e-6 m/s of velocity at every tick, and the same decisions
// (mode, scaled or not, end tick).
#include <cmath>

#include "aquaservo/loop/fixed_step.h"
#include "aquaservo/motion/generator.h"
#include "check.h"

using namespace aquaservo;
using Fx = loop::StepFixed;

namespace {

struct Worst {
  double position_m = 0, velocity_mps = 0, accel_mps2 = 0;
  int decisions_differ = 0;
};

void compare(const core::Reference<Fx>& f, const core::Reference<double>& d, Worst& w) {
  w.position_m = std::fmax(w.position_m, std::fabs(f.position_m.to_double() - d.position_m));
  w.velocity_mps = std::fmax(w.velocity_mps, std::fabs(f.velocity_mps.to_double() - d.velocity_mps));
  w.accel_mps2 = std::fmax(w.accel_mps2, std::fabs(f.accel_mps2.to_double() - d.accel_mps2));
}

// The same move planned in both generators at the default limits.
struct Pair {
  motion::Limits l = motion::default_limits();
  motion::GeneratorT<Fx> f;
  motion::GeneratorT<double> d;
  Pair(float start_m, float target_m) : f(start_m, l), d(start_m, l) {
    f.move_to(target_m, l);
    d.move_to(target_m, l);
  }
};

// A 50 mm move at the default limits, unpaced, then re-targeted mid-move.
void test_unpaced() {
  Pair p(0.25f, 0.30f);
  const motion::Limits l = p.l;
  motion::GeneratorT<Fx>& gf = p.f;
  motion::GeneratorT<double>& gd = p.d;
  Worst w;
  for (int k = 0; k < 1500; ++k) {
    if (k == 400) {
      gf.move_to(0.27f, l);
      gd.move_to(0.27f, l);
    }
    compare(gf.step(), gd.step(), w);
    if (gf.moving() != gd.moving()) ++w.decisions_differ;
  }
  CHECK(w.position_m <= 1e-9);
  CHECK(w.velocity_mps <= 1e-6);
  CHECK(w.accel_mps2 <= 1e-3);
  CHECK(w.decisions_differ == 0);
  CHECK(!gf.moving());
  // At rest on the target exactly (the float target's value in T).
  CHECK(gf.reference().position_m == Fx(static_cast<double>(0.27f)));
}

// Paced: the axis lags 3 mm behind the reference for 300 ticks of the
// cruise (above Pacing::kSlowAboveM), then follows; time slows and
// recovers, and the rest runs at the frozen scale.
void test_paced() {
  Pair p(0.25f, 0.35f);
  motion::GeneratorT<Fx>& gf = p.f;
  motion::GeneratorT<double>& gd = p.d;
  Worst w;
  int scaled_ticks = 0;
  for (int k = 0; k < 3000; ++k) {
    const double lag = k > 300 && k < 600 ? 3e-3 : 0.0;
    const double yd = gd.reference().position_m - lag;
    const auto& rf = gf.step(Fx(yd));
    const auto& rd = gd.step(yd);
    compare(rf, rd, w);
    if (gf.scaled() != gd.scaled() || gf.moving() != gd.moving()) ++w.decisions_differ;
    if (gd.scaled()) ++scaled_ticks;
  }
  CHECK(scaled_ticks > 100);  // the paced path ran
  CHECK(w.position_m <= 1e-9);
  CHECK(w.velocity_mps <= 1e-6);
  CHECK(w.decisions_differ == 0);
  CHECK(!gf.moving());
}

}  // namespace

int main() {
  test_unpaced();
  test_paced();
  return test::finish("test_motion_fixed");
}
