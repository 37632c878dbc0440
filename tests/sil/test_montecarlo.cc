// A seeded sample of the Monte Carlo (300 nonlinear plants): the draw stays
// in its stated ranges and is repeatable, every long step settles, no run
// of either step is left oscillating, and every short step that does not
// settle is at rest with a steady offset beyond the 0.1 mm band (leakage
// and valve overlap against a controller without integral action).
#include <cmath>
#include <cstdio>

#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/montecarlo.h"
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
  std::vector<double> ts[2];
  for (const plant_sim::McResult& r : res) {
    for (int s = 0; s < 2; ++s) {
      const double band = s == 0 ? 1e-4 : 6e-4;  // 2 % of 5 mm and of 30 mm
      CHECK(r.residual_pp_m[s] < band);          // nothing left oscillating
      if (r.settled[s]) {
        ++settled[s];
        ts[s].push_back(r.settling_time_s[s]);
      } else {
        CHECK(std::fabs(r.final_error_m[s]) > band);  // an offset, at rest
      }
    }
  }
  std::printf("%d plants, seed 1: short %d settled (p50 %.3f s, p95 %.3f s), long %d settled "
              "(p50 %.3f s, p95 %.3f s)\n",
              kPlants, settled[0], plant_sim::percentile(ts[0], 50), plant_sim::percentile(ts[0], 95),
              settled[1], plant_sim::percentile(ts[1], 50), plant_sim::percentile(ts[1], 95));
  CHECK(settled[1] == kPlants);
  CHECK(settled[0] > kPlants / 2);
  // The long step is saturation-limited: no plant beats the nominal linear
  // figure by much, and none takes more than twice it.
  CHECK(plant_sim::percentile(ts[1], 0) > 0.25 && plant_sim::percentile(ts[1], 100) < 0.62);
}

}  // namespace

int main() {
  test_draw_ranges();
  test_sample();
  return aquaservo::test::finish("test_montecarlo");
}
