// Issue 18: designs that scale to the plant, run. The defaults on the
// issue's slow plant (Kqa 0.005, wn 60, delta 0.2) are the paper's closed
// loop scaled by lambda = 60/180 = 1/3 in frequency, so its short step
// settles in 3 x the paper's 87 ms; the valve stage in the linear and the
// nonlinear plant as the parameter set gives it.
#include <cmath>
#include <cstdio>

#include "aquaservo/params/design_check.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "check.h"

using namespace aquaservo;

namespace {

plant_sim::Trace run(const params::ParamSet& set, double noise_m, std::int64_t ticks,
                     plant_sim::PlantKind plant = plant_sim::PlantKind::kLinear) {
  plant_sim::RunSpec spec;
  spec.scenario = plant_sim::Scenario::kShort;
  spec.plant = plant;
  spec.axis = set;
  spec.ticks = ticks;
  spec.converters.noise_std_m = noise_m;
  spec.converters.seed = 1;
  return plant_sim::run_sil(spec);
}

// Peak-to-peak of the true position over the last fraction of the run.
double tail_pp(const plant_sim::Trace& t, double fraction) {
  const double t0 = t.rows.back().t_s * (1.0 - fraction);
  return plant_sim::peak_to_peak(t, t0, t.rows.back().t_s + 1.0);
}

// Kqa 0.005, wn 60, delta 0.2, 5 um noise, defaults: accepted (loop_check
// tests the verdict) and it works: settles in 3 x 87 ms within 10 %,
// overshoot below 1 %, never at the valve's rail, the last 20 % of 2 s
// quiet to the noise's own level.
void test_slow_plant_defaults() {
  params::ParamSet set{};
  set.plant_kqa_m_per_s_per_v = 0.005;
  set.plant_wn_rad_s = 60.0;
  set.plant_damping = 0.2;
  set.sensor_noise_std_m = 5e-6;
  CHECK(params::check_design(set).ok());
  const plant_sim::Trace t = run(set, 5e-6, 2000);
  const plant_sim::Summary s = plant_sim::summarize(t, 0.275);
  const double pp = tail_pp(t, 0.2);
  std::printf("slow plant, defaults: settled %d in %.3f s, overshoot %.3f %%, saturated %.3f s, "
              "u std %.3f V, position p-p over the last 0.4 s %.2f um\n",
              s.settled, s.settling_time_s, s.overshoot_pct, s.saturation_time_s, s.u_std_v, 1e6 * pp);
  CHECK(s.settled);
  CHECK_NEAR(s.settling_time_s, 3.0 * 0.087, 0.1 * 3.0 * 0.087);
  CHECK(s.overshoot_pct < 1.0);
  CHECK(s.saturation_time_s == 0.0);
  CHECK(pp < 5e-6);          // no oscillation: below the 5 um sensor noise itself
  CHECK(s.u_std_v < 0.25);   // loop_check's 0.187 V rms prediction, +-30 %
  CHECK(s.u_std_v > 0.13);
}

// The paper's actuator behind a 100 Hz valve (linear ValvePlant): the
// design the check accepts settles, its overshoot bounded by the margins
// (5 %, against 0.75 % with the ideal valve).
void test_paper_with_valve() {
  params::ParamSet set{};
  set.valve_bandwidth_hz = 100.0;
  const plant_sim::Trace t = run(set, 0.0, 1000);
  const plant_sim::Summary s = plant_sim::summarize(t, 0.275);
  std::printf("paper + 100 Hz valve (linear): settled %d in %.3f s, overshoot %.2f %%\n", s.settled,
              s.settling_time_s, s.overshoot_pct);
  CHECK(s.settled && s.settling_time_s < 0.2);
  CHECK(s.overshoot_pct > 1.0 && s.overshoot_pct < 6.0);
  CHECK(tail_pp(t, 0.2) < 1e-7);
  // Without the valve key the linear plant is exactly the paper's.
  params::ParamSet ideal{};
  const plant_sim::Trace a = run(ideal, 0.0, 300);
  plant_sim::RunSpec plain;
  plain.scenario = plant_sim::Scenario::kShort;
  plain.ticks = 300;
  const plant_sim::Trace b = plant_sim::run_sil(plain);
  bool same = a.rows.size() == b.rows.size();
  for (std::size_t i = 0; same && i < a.rows.size(); ++i) same = a.rows[i].u_v == b.rows[i].u_v;
  CHECK(same);
}

// The nonlinear plant takes valve.bandwidth_hz as its second-order spool:
// a 100 Hz spool settles the short step (0.19 s; overshoot 11.7 %, the
// step law saturates the valve for 1 ms and the spool lags it); a 5 Hz
// one (refused by the check) does not settle in 1.5 s.
void test_nonlinear_spool() {
  for (double f : {100.0, 5.0}) {
    params::ParamSet set{};
    set.valve_bandwidth_hz = f;
    const plant_sim::Trace t = run(set, 0.0, 1500, plant_sim::PlantKind::kNonlinear);
    const plant_sim::Summary s = plant_sim::summarize(t, 0.275);
    std::printf("nonlinear, %g Hz spool: settled %d in %.3f s, overshoot %.2f %%\n", f, s.settled,
                s.settling_time_s, s.overshoot_pct);
    if (f == 100.0) CHECK(s.settled && s.settling_time_s < 0.25 && s.overshoot_pct < 15.0);
    else CHECK(!s.settled || s.settling_time_s > 1.0 || s.overshoot_pct > 30.0);
  }
}

}  // namespace

int main() {
  test_slow_plant_defaults();
  test_paper_with_valve();
  test_nonlinear_spool();
  return aquaservo::test::finish("test_scaled_design");
}
