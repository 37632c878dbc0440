// aquabench family-mc: Monte Carlo over the data-sheet family (issue 18).
// For each cylinder of --dir, --draws physical descriptions drawn within
// +-20 % of the file's (seeded, the seed logged), each derived, designed
// with the defaults, checked with its valve and a 1-tick delay and, when
// accepted, run through the 5 % profiled move on its nonlinear cylinder.
// Reports per cylinder the acceptance, the stable runs, the settle-time
// median and spread and the margins; exit 1 when an accepted run is not
// stable (the issue: every run of the benchmark is stable).
#include <cstdio>
#include <string>
#include <vector>

#include "aquaservo/cli/errors.h"
#include "aquaservo/cli/output.h"
#include "aquaservo/plant_sim/family_montecarlo.h"
#include "commands.h"

namespace aquaservo::aquabench {
namespace {

struct FamilyMcOptions {
  std::string dir = "docs/cylinders";
  int draws = 1000;
  std::uint64_t seed = 18;
  std::string out;
};

cli::Command family_mc_command(FamilyMcOptions& o) {
  return {"aquabench family-mc",
          "Monte Carlo over the data-sheet family: physical parameters drawn +-20 %, derived, designed, "
          "checked and run (5 % move, nonlinear plant, valve, 5 um noise)", {
      cli::text("--dir", "DIR", o.dir, "a directory of .params files", "the family (default docs/cylinders)"),
      cli::integer("--draws", "N", "", o.draws, 1, 100000, "draws per cylinder"),
      cli::integer("--seed", "S", "", o.seed, 0, UINT64_MAX, "seed of the draws (logged)"),
      cli::output("--out", o.out, "write the Markdown table here too"),
  }, "stable: settled (2 % band, 0.1 mm floor), position p-p over the last 20 % <= 20 um, valve off its rail."};
}

}  // namespace

int cmd_family_mc(int argc, char** argv) {
  FamilyMcOptions o;
  if (!cli::parse(family_mc_command(o), argc, argv)) return 0;
  std::vector<plant_sim::FamilyMember> family;
  std::string why;
  if (!plant_sim::read_family(o.dir, family, why)) throw cli::UsageError("--dir: " + why);
  for (const auto& m : family)
    if (!m.file.physical) throw cli::UsageError("--dir: " + m.name + ".params has no physical keys to draw");
  std::printf("aquabench family-mc: %zu cylinders x %d draws, seed %llu\n", family.size(), o.draws,
              static_cast<unsigned long long>(o.seed));
  std::vector<plant_sim::FamilyMcSummary> all;
  bool all_stable = true;
  for (const auto& m : family) {
    all.push_back(plant_sim::run_family_mc(m, o.draws, o.seed));
    all_stable = all_stable && all.back().stable == all.back().accepted;
    std::fprintf(stderr, "  %s done\n", m.name.c_str());
  }
  const std::string table = plant_sim::family_mc_markdown(all, o.seed);
  std::fputs(table.c_str(), stdout);
  if (!o.out.empty()) cli::write_output("--out", o.out, table);
  if (!all_stable) std::printf("NOT every accepted run is stable\n");
  return all_stable ? 0 : cli::kFailureExit;
}

}  // namespace aquaservo::aquabench
