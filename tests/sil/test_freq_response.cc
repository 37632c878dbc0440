// The frequency-response reduction and model (freq_response.h) against
// exact answers: the plan puts whole periods in whole ticks; correlation
// over whole periods returns a sine's complex amplitude exactly, blind to
// an offset and a harmonic; the model's plant at low frequency is the ZOH
// integrator of G(s) = Kqa wn^2 / (s (s^2 + 2 delta wn s + wn^2)), i.e.
// G(jw) e^(-j w Ts/2); the model's closed loop with the feedforward tracks
// a slow sine exactly (0 dB, 0 deg).
#include <cmath>
#include <complex>

#include "aquaservo/params/design_check.h"
#include "aquaservo/plant_sim/freq_response.h"
#include "aquaservo/plant_sim/loop_check.h"
#include "check.h"

using namespace aquaservo;

int main() {
  const double ts = 1e-3, pi = 3.14159265358979323846;
  const auto plan = plant_sim::excitation_plan(1.0, 50.0, 24, 2, 0.5, ts);
  CHECK(plan.size() == 24);
  CHECK_NEAR(plan.front().f_hz, 1.0, 1e-12);
  CHECK_NEAR(plan.back().f_hz, 50.0, 1e-12);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const auto& e = plan[i];
    CHECK(e.cycles >= 2);
    CHECK(static_cast<double>(e.window_ticks) * ts >= 0.5 - 1e-9);
    CHECK_NEAR(e.f_hz * static_cast<double>(e.window_ticks) * ts, e.cycles, 1e-9);
    if (i > 0) CHECK(e.f_hz > plan[i - 1].f_hz);
  }

  // 3 periods of 7 Hz fill 3000/7 ticks only approximately; take the
  // plan's own: f = cycles / (ticks Ts).
  const auto& e = plan[10];
  std::vector<double> x;
  const double a = 2e-3, phi = 0.7;
  for (std::int64_t i = 0; i < e.window_ticks; ++i) {
    const double t = static_cast<double>(i) * ts;
    x.push_back(0.25 + a * std::sin(2 * pi * e.f_hz * t + phi) + 5e-4 * std::sin(2 * pi * 2 * e.f_hz * t));
  }
  const std::complex<double> c = plant_sim::correlate(x, e.f_hz, ts);
  CHECK_NEAR(std::abs(c), a, 1e-12);
  CHECK_NEAR(std::arg(c), phi - pi / 2, 1e-9);

  const params::ParamSet set{};
  const params::DesignCheck d = params::check_design(set, ts);
  CHECK(d.ok());
  const plant_sim::LoopPlant lp{plant_sim::judged_plant(set).valve, 0};
  for (double f : {0.2, 1.0}) {
    const double w = 2 * pi * f, kqa = d.plant.kqa_mps_per_v, wn = d.plant.wn_rad_s, dl = d.plant.delta;
    const std::complex<double> jw(0.0, w);
    const std::complex<double> g = kqa * wn * wn / (jw * (jw * jw + 2.0 * dl * wn * jw + wn * wn)) *
                                   std::polar(1.0, -w * ts / 2);
    const plant_sim::ResponsePoint m = plant_sim::model_response(d, lp, f, ts);
    CHECK_NEAR(plant_sim::gain_db(m.plant), plant_sim::gain_db(g), 0.01);
    CHECK_NEAR(plant_sim::phase_deg_near(m.plant, -90.0), plant_sim::phase_deg_near(g, -90.0), 0.05);
    CHECK_NEAR(plant_sim::gain_db(m.closed_loop), 0.0, 0.01);
    CHECK_NEAR(plant_sim::phase_deg_near(m.closed_loop, 0.0), 0.0, 0.05);
  }
  // One tick of model delay is w Ts of phase, nothing of gain.
  const plant_sim::ResponsePoint p0 = plant_sim::model_response(d, lp, 20.0, ts);
  const plant_sim::ResponsePoint p1 = plant_sim::model_response(d, {lp.valve, 1}, 20.0, ts);
  CHECK_NEAR(plant_sim::gain_db(p1.plant / p0.plant), 0.0, 1e-9);
  CHECK_NEAR(plant_sim::phase_deg_near(p1.plant / p0.plant, 0.0), -360.0 * 20.0 * ts, 1e-6);
  return test::finish("test_freq_response");
}
