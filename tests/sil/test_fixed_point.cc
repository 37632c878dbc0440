// Issue 20: the fixed-point loop (loop::StepFixed) against the loop over
// double on the paper's short and long steps, the Kalman run at 5 um noise
// and the profiled moves of the motion tests, plus the measured estimator
// and a parameter set's integral trim (the shell's other T paths). At every tick the plant
// position may differ by at most 1 um and the valve command by at most
// 2 mV (float itself is 5.9 mV off double on the short step: the observer
// amplifies one float ulp of innovation). Plus golden hashes of the fixed
// runs: the integer arithmetic is the same on every compiler and core.
#include <cinttypes>
#include <cmath>
#include <cstdio>

#include "check.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "sil_helpers.h"

using namespace aquaservo;
using plant_sim::Arithmetic;
using plant_sim::RunSpec;

namespace {

struct Case {
  const char* name;
  RunSpec spec;
  std::uint64_t golden;  // command_hash of the fixed-point run
};

RunSpec step(plant_sim::Scenario s, core::Estimator e) {
  RunSpec r;
  r.scenario = s;
  r.controller.estimator = e;
  return r;
}

RunSpec kalman_5um() {
  RunSpec r;
  r.ticks = 1000;
  r.converters.noise_std_m = 5e-6;
  r.controller.observer_gain = core::ObserverGain::kKalman;
  r.controller.design_noise_std_m = 5e-6f;
  r.controller.design_resolution_m = static_cast<float>(plant_sim::design_resolution_m(r.converters));
  return r;
}

RunSpec move(double start_m, double target_m, double seconds) {
  RunSpec s;
  s.setpoint.kind = plant_sim::SetpointKind::kMove;
  s.setpoint.start_m = start_m;
  s.setpoint.target_m = target_m;
  s.ticks = static_cast<std::int64_t>(std::llround(seconds / core::kControlPeriodS));
  return s;
}

// A parameter set with the outer loop's integral trim (5 rad/s) on a
// plant 20 % slower than designed for, so the trim has work to do.
RunSpec integral_trim() {
  RunSpec r;
  r.scenario = plant_sim::Scenario::kLong;
  r.ticks = 1000;
  params::ParamSet set{};
  set.design_integral_rad_s = 5.0;
  r.axis = set;
  r.scales.kqa = 0.8;
  r.converters = plant_sim::converters_of(r);
  return r;
}

plant_sim::Trace run_as(RunSpec s, Arithmetic a) {
  s.arithmetic = a;
  return plant_sim::run_sil(s);
}

}  // namespace

int main() {
  const Case cases[] = {
      {"short/observer", step(plant_sim::Scenario::kShort, core::Estimator::kObserver), 0x078c1dcd962ab32aull},
      {"long/observer", step(plant_sim::Scenario::kLong, core::Estimator::kObserver), 0x9d4bcdc561e72155ull},
      {"long/differentiator", step(plant_sim::Scenario::kLong, core::Estimator::kDifferentiator), 0x6cfbee475d836716ull},
      {"short/kalman 5 um", kalman_5um(), 0x416385f0a8f38a06ull},
      {"short move", move(0.275, 0.280, 0.6), 0x95394b6047c614b2ull},
      {"long move", move(0.250, 0.280, 0.6), 0x38abb97603e22222ull},
      {"50 mm move", move(0.250, 0.300, 1.5), 0x5afdb2c25d80c12bull},
      {"long/measured", step(plant_sim::Scenario::kLong, core::Estimator::kMeasured), 0x3ec40053f98164c5ull},
      {"long/integral trim", integral_trim(), 0xe2e6bb23352e7976ull},
  };
  double worst_float_u = 0.0;
  for (const Case& c : cases) {
    const plant_sim::Trace fx = run_as(c.spec, Arithmetic::kFixed);
    const plant_sim::Trace db = run_as(c.spec, Arithmetic::kDouble);
    const plant_sim::Trace fl = run_as(c.spec, Arithmetic::kFloat);
    CHECK(fx.rows.size() == db.rows.size() && fx.rows.size() >= 601);
    double dx = 0.0, du = 0.0, fu = 0.0;
    for (std::size_t k = 0; k < fx.rows.size() && k < db.rows.size(); ++k) {
      dx = std::fmax(dx, std::fabs(fx.rows[k].x[0] - db.rows[k].x[0]));
      du = std::fmax(du, std::fabs(fx.rows[k].u_v - db.rows[k].u_v));
      fu = std::fmax(fu, std::fabs(fl.rows[k].u_v - db.rows[k].u_v));
    }
    worst_float_u = std::fmax(worst_float_u, fu);
    const std::uint64_t h = plant_sim::command_hash(fx);
    std::printf("%-20s fixed-double: position %.3e m, valve %.3e V (float-double valve %.3e V) hash 0x%016" PRIx64 "\n",
                c.name, dx, du, fu, h);
    CHECK(dx <= 1e-6);
    CHECK(du <= 2e-3);
    if (h != c.golden) {
      std::fprintf(stderr, "%s: hash 0x%016" PRIx64 ", golden 0x%016" PRIx64 "\n", c.name, h, c.golden);
      test::fail(__FILE__, __LINE__, c.name);
    }
    CHECK(plant_sim::command_hash(run_as(c.spec, Arithmetic::kFixed)) == h);  // repeatable
  }
  // The comparison can fail: float, the arithmetic the issue sets the
  // bar against, misses the 2 mV bound on these runs.
  CHECK(worst_float_u > 2e-3);
  return test::finish("test_fixed_point");
}
