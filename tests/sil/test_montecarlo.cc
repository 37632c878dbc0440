// A seeded sample of the Monte Carlo (300 nonlinear plants, nominal design
// with the direction compensation from the cylinder's areas): the draw
// stays in its stated ranges and is repeatable, every long step settles,
// no run of either step is left oscillating, every run at rest ends at the
// error e = g u_hold the P outer loop (no integral action) needs to hold
// the command the plant needs to stand still (valve overlap, leakage; g
// from the design alone), and the short steps that do not settle are
// exactly those whose e exceeds the 0.1 mm band.
#include <cmath>
#include <cstdio>

#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/montecarlo.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "check.h"

using namespace aquaservo;

namespace {

void test_draw_ranges() {
  const plant_sim::CylinderParams base = plant_sim::nonlinear_defaults();
  const plant_sim::McRanges r;
  plant_sim::GaussianNoise a(5), b(5);
  for (int i = 0; i < 1000; ++i) {
    const plant_sim::CylinderParams p = plant_sim::draw_plant(base, r, a);
    const plant_sim::CylinderParams q = plant_sim::draw_plant(base, r, b);
    CHECK(p.mass_kg == q.mass_kg && p.coulomb_n == q.coulomb_n);  // seeded: repeatable
    CHECK(p.bulk_modulus_pa >= r.bulk_modulus_pa[0] && p.bulk_modulus_pa <= r.bulk_modulus_pa[1]);
    CHECK(p.mass_kg >= r.mass_kg[0] && p.mass_kg <= r.mass_kg[1]);
    CHECK(p.coulomb_n >= r.coulomb_n[0] && p.coulomb_n <= r.coulomb_n[1]);
    CHECK(p.overlap >= r.overlap[0] && p.overlap <= r.overlap[1]);
    CHECK(p.kv_m3_per_s_sqrt_pa >= base.kv_m3_per_s_sqrt_pa * r.kv_scale[0] &&
          p.kv_m3_per_s_sqrt_pa <= base.kv_m3_per_s_sqrt_pa * r.kv_scale[1]);
  }
}

void test_sample() {
  constexpr int kPlants = 300;
  const std::vector<plant_sim::McResult> res = plant_sim::run_montecarlo(kPlants, 1);
  CHECK(res.size() == kPlants);
  int settled[2] = {0, 0};
  const double g = plant_sim::hold_error_per_volt();
  // The nominal loop: 1/Kp = 0.4 mm/V times the observer's share.
  CHECK(g > 1.0 / 2500.0 && g < 3.0 / 2500.0);
  double worst_fit = 0.0;  // largest |e - g u_hold| at rest, m
  int rest[2] = {0, 0};
  std::vector<double> ts[2];
  for (const plant_sim::McResult& r : res) {
    for (int s = 0; s < 2; ++s) {
      const double band = s == 0 ? 1e-4 : 6e-4;  // 2 % of 5 mm and of 30 mm
      CHECK(r.residual_pp_m[s] < band);          // nothing left oscillating
      // Every run ends at rest with the error the P outer loop needs to
      // hold the command the plant needs to stand still (valve overlap,
      // leakage): e = g u_hold, g from the design alone.
      // (Checked on the runs at rest at 1 s: moving less than 10 um over
      // the last 0.3 s; a few settled runs still creep.)
      const double predicted = g * r.hold_v[s];
      const bool at_rest = r.residual_pp_m[s] < 1e-5;
      if (at_rest) {
        ++rest[s];
        CHECK(std::fabs(r.final_error_m[s] - predicted) < 0.1 * std::fabs(predicted) + 5e-6);
        worst_fit = std::fmax(worst_fit, std::fabs(r.final_error_m[s] - predicted));
      }
      if (r.settled[s]) {
        ++settled[s];
        ts[s].push_back(r.settling_time_s[s]);
        if (at_rest) CHECK(std::fabs(predicted) < 1.1 * band);
      } else {
        // An offset, at rest: exactly the plants whose holding command
        // needs an error beyond the band.
        // (A few still creep into that offset at 1 s; they are at it.)
        CHECK(std::fabs(r.final_error_m[s]) > band);
        CHECK(std::fabs(r.final_error_m[s] - predicted) < 0.1 * std::fabs(predicted) + 5e-6);
        CHECK(std::fabs(predicted) > 0.9 * band);
      }
    }
  }
  std::printf("%d plants, seed 1: short %d settled (p50 %.3f s, p95 %.3f s), long %d settled "
              "(p50 %.3f s, p95 %.3f s)\n",
              kPlants, settled[0], plant_sim::percentile(ts[0], 50), plant_sim::percentile(ts[0], 95),
              settled[1], plant_sim::percentile(ts[1], 50), plant_sim::percentile(ts[1], 95));
  std::printf("  at rest at 1 s: short %d, long %d; e = g u_hold within %.1f um (g = %.3g m/V)\n", rest[0],
              rest[1], 1e6 * worst_fit, g);
  CHECK(settled[1] == kPlants);
  // The short steps that settle are the plants needing less than
  // band / g = 0.105 V to stand still; the draw (overlap 0..1 % = 0..0.1 V
  // plus the leakage's share) puts about three quarters there (10,000
  // plants: 75.9 %, docs/results.md).
  CHECK(settled[0] >= 0.7 * kPlants && settled[0] <= 0.82 * kPlants);
  // The long step is saturation-limited: no plant beats the nominal linear
  // figure by much, and none takes more than twice it.
  CHECK(plant_sim::percentile(ts[1], 0) > 0.25 && plant_sim::percentile(ts[1], 100) < 0.62);
}

// The same sample with the loop's optional integral action (setpoint
// trim, wi = 5 rad/s, design.integral_rad_s): the standing error that kept
// a quarter of the short steps out of the band is integrated away, so
// every plant settles both steps, and nothing is left oscillating.
void test_sample_integral() {
  constexpr int kPlants = 300;
  const std::vector<plant_sim::McResult> res = plant_sim::run_montecarlo(kPlants, 1, {}, true, 5.0);
  int settled[2] = {0, 0};
  std::vector<double> ts[2];
  for (const plant_sim::McResult& r : res)
    for (int s = 0; s < 2; ++s) {
      const double band = s == 0 ? 1e-4 : 6e-4;
      CHECK(r.residual_pp_m[s] < band);
      if (r.settled[s]) {
        ++settled[s];
        ts[s].push_back(r.settling_time_s[s]);
      }
    }
  std::printf("%d plants, seed 1, integral action 5 rad/s: short %d settled (p50 %.3f s, p95 %.3f s), "
              "long %d settled (p50 %.3f s)\n",
              kPlants, settled[0], plant_sim::percentile(ts[0], 50), plant_sim::percentile(ts[0], 95),
              settled[1], plant_sim::percentile(ts[1], 50));
  CHECK(settled[0] == kPlants && settled[1] == kPlants);
}

// The integral action on the worst corner for a standing error (1 %
// overlap, 5e-13 leakage, 300 N friction): no error left and no limit
// cycle through the overlap's dead band over 3 s; off, the default, the
// error is the P loop's g u_hold.
void test_integral_corner() {
  plant_sim::CylinderParams p = plant_sim::nonlinear_defaults();
  p.overlap = 0.01;
  p.leak_m3_per_s_pa = 5e-13;
  p.coulomb_n = 300.0;
  for (double wi : {0.0, 5.0}) {
    plant_sim::RunSpec spec;
    spec.scenario = plant_sim::Scenario::kShort;
    spec.plant = plant_sim::PlantKind::kNonlinear;
    spec.cylinder_given = true;
    spec.cylinder = p;
    spec.ticks = 3000;
    params::ParamSet set{};
    set.valve_extend_retract_ratio = plant_sim::extend_retract_ratio(p);
    set.design_integral_rad_s = wi;
    spec.axis = set;
    const plant_sim::Trace t = plant_sim::run_sil(spec);
    const plant_sim::Summary m = plant_sim::summarize(t, 0.275);
    const double pp = plant_sim::peak_to_peak(t, 2.7, 3.01);
    std::printf("corner, integral %g rad/s: settled %d in %.3f s, error at 3 s %.1f um, last 0.3 s moves %.2f um\n",
                wi, m.settled ? 1 : 0, m.settling_time_s, 1e6 * m.final_error_m, 1e6 * pp);
    CHECK(pp < 2e-6);
    if (wi == 0.0) {
      CHECK(!m.settled && std::fabs(m.final_error_m) > 1e-4);
      // That error is g u_hold (u_hold: the command before the direction
      // compensation, as run_montecarlo takes it).
      const double ua = t.rows.back().u_v, r = set.valve_extend_retract_ratio;
      const double hold_v = ua > 0.0 ? ua * 2.0 * r / (1.0 + r) : ua * 2.0 / (1.0 + r);
      const double predicted = plant_sim::hold_error_per_volt() * hold_v;
      std::printf("  off: g u_hold %.1f um\n", 1e6 * predicted);
      CHECK(std::fabs(m.final_error_m - predicted) < 0.1 * std::fabs(predicted) + 5e-6);
    }
    if (wi > 0.0) CHECK(m.settled && std::fabs(m.final_error_m) < 5e-6 && m.settling_time_s < 0.6);
  }
}

}  // namespace

int main() {
  test_draw_ranges();
  test_sample();
  test_sample_integral();
  test_integral_corner();
  return aquaservo::test::finish("test_montecarlo");
}
