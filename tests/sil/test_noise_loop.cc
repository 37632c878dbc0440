// Closed loop with a noisy position sensor: the "numbers to reach".
#include <cmath>
#include <cstdio>

#include "aquaservo/plant_sim/valve_activity.h"
#include "check.h"
#include "sil_helpers.h"

using namespace aquaservo;
using plant_sim::RunSpec;
using plant_sim::Scenario;

namespace {

// Kalman gain designed for the run's own sensor, as `aquasim run --observer kalman` does.
void use_kalman(RunSpec& s, double disturbance) {
  s.controller.observer_gain = core::ObserverGain::kKalman;
  s.controller.design_noise_std_m = static_cast<float>(plant_sim::design_noise_std_m(s.converters));
  s.controller.design_resolution_m = static_cast<float>(plant_sim::design_resolution_m(s.converters));
  s.controller.disturbance_v_rt_hz = static_cast<float>(disturbance);
}

void explore() {
  for (double dist : {1e-4, 3e-4, 1e-3, 3e-3, 1e-2})
    for (int variant = 0; variant < 4; ++variant) {
      const auto t = test::run_case(Scenario::kShort, [&](RunSpec& s) {
        s.ticks = 1000;
        s.converters.noise_std_m = 5e-6;
        if (variant == 1) s.scales.kqa = 1.2;
        if (variant == 2) s.scales.wn = 1.2;
        if (variant == 3) { s.converters.noise_std_m = 0; s.converters.adc_bits = 12; }
        use_kalman(s, dist);
      });
      const auto sum = plant_sim::summarize(t, 0.275);
      const auto a = plant_sim::valve_activity(t, 0.5);
      std::printf("dist %g variant %d: settle %.4f settled %d u_std(0.5) %.4g pp %.4g jitter %.3g\n", dist, variant,
                  sum.settling_time_s, sum.settled, a.u_std_v, a.u_peak_to_peak_v, a.position_jitter_m);
    }
  for (int variant = 0; variant < 2; ++variant) {
    const auto t = test::run_case(Scenario::kShort, [&](RunSpec& s) {
      s.ticks = 1000;
      if (variant == 1) s.converters.noise_std_m = 5e-6;
    });
    const auto sum = plant_sim::summarize(t, 0.275);
    const auto a = plant_sim::valve_activity(t, 0.5);
    std::printf("poles variant %d: settle %.4f u_std %.4g\n", variant, sum.settling_time_s, a.u_std_v);
  }
}

}  // namespace

int main() {
  explore();
  return test::finish("test_noise_loop");
}
