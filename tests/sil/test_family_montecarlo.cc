// A seeded sample of the family Monte Carlo (issue 18; the benchmark is
// `aquabench family-mc`, >= 1000 draws per cylinder): 10 draws of each of
// the 10 cylinders, physical parameters within +-20 % of the file's,
// seed 18 (logged). Required:
//  - every draw whose default design the check accepts runs its 5 %
//    profiled move stably: settled (2 % band, 0.1 mm floor), position p-p
//    over the last 20 % <= 20 um, the valve off its rail;
//  - every refused draw names its reason (one line, not "design accepted");
//  - at least 100 draws in all.
// Acceptance itself is counted and printed, not required: a drawn rig may
// pair a cylinder with a valve too slow for it, which the check must
// refuse (docs/design.md, "Monte Carlo over the family").
#include <cstdio>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/family_montecarlo.h"
#include "check.h"

using namespace aquaservo;

int main() {
  std::setvbuf(stdout, nullptr, _IONBF, 0);
  constexpr std::uint64_t kSeed = 18;
  constexpr int kDraws = 10;
  std::vector<plant_sim::FamilyMember> family;
  std::string why;
  CHECK(plant_sim::read_family(AQUASERVO_CYLINDERS_DIR, family, why));
  std::printf("seed %llu, %d draws per cylinder\n", static_cast<unsigned long long>(kSeed), kDraws);
  int draws = 0, accepted = 0;
  for (const plant_sim::FamilyMember& m : family) {
    CHECK(m.file.physical.has_value());
    for (int i = 0; i < kDraws; ++i) {
      const plant_sim::FamilyMcDraw d = plant_sim::run_family_draw(m.file, kSeed, static_cast<std::uint64_t>(i));
      ++draws;
      if (!d.accepted) {
        std::printf("  %s #%d (wn %.1f rad/s): refused: %s\n", m.name.c_str(), i, d.wn_rad_s, d.reason.c_str());
        CHECK(!d.reason.empty() && d.reason != "design accepted");
        continue;
      }
      ++accepted;
      if (!d.stable)
        std::printf("  %s #%d: NOT stable: settle %.4f s, tail p-p %.2f um, tail |u| %.3f V\n", m.name.c_str(), i,
                    d.run.settle_s, d.run.tail_pp_m * 1e6, d.run.tail_max_u_v);
      CHECK(d.stable);
    }
  }
  std::printf("%d draws, %d accepted, every accepted run stable: %s\n", draws, accepted,
              test::failures() == 0 ? "yes" : "no");
  CHECK(draws >= 100);
  return test::finish("test_family_montecarlo");
}
