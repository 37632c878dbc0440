// Monte Carlo over the data-sheet family (issue 18): for each cylinder of
// docs/cylinders, physical parameters drawn uniformly within +-20 % of the
// file's (seeded), the model derived again from the draw, the default
// design checked with the valve and the 1-tick delay, and, when accepted,
// the family's 5 % profiled move run on the drawn nonlinear cylinder with
// its valve and 5 um noise. `aquabench family-mc` runs >= 1000 draws per
// cylinder (a benchmark); test_family_montecarlo a seeded sample of >= 100.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/family.h"

namespace aquaservo::plant_sim {

/// Half-width of every draw, as a fraction of the file's value.
inline constexpr double kFamilyMcSpread = 0.2;

/// One draw of one cylinder.
struct FamilyMcDraw {
  bool accepted = false;     ///< the default design passed the check
  std::string reason;        ///< the check's one line (accepted: "design accepted")
  double wn_rad_s = 0.0;     ///< derived from the draw
  double kqa = 0.0;
  double gain_margin_db = 0.0;   ///< valid when accepted
  double phase_margin_deg = 0.0;
  FamilyRun run{};           ///< the 5 % move, valid when accepted
  bool stable = false;       ///< accepted, settled, tail p-p <= 20 um, not at the rail
};

/// Draws the file's physical keys (bore, rod, mass, friction, leakage,
/// dead volumes, supply, rated flow, bulk modulus) and the valve's
/// bandwidth, each uniformly in [0.8, 1.2] x the file's, from rng state
/// seed (splitmix64 per draw: draw i of a seed is the same whatever ran
/// before), derives the plant again, checks the default design and runs
/// the 5 % move. f must have physical keys.
FamilyMcDraw run_family_draw(const ParamFileResult& f, std::uint64_t seed, std::uint64_t draw);

/// Statistics of n draws of one cylinder.
struct FamilyMcSummary {
  std::string name;
  int draws = 0;
  int accepted = 0;
  int stable = 0;                 ///< of the accepted
  std::vector<std::string> refusals;  ///< distinct refusal reasons' first words, counted in the text
  std::vector<int> refusal_counts;
  double settle_median_s = 0.0, settle_p5_s = 0.0, settle_p95_s = 0.0;  ///< accepted runs
  double gm_min_db = 0.0, gm_median_db = 0.0;
  double pm_min_deg = 0.0, pm_median_deg = 0.0;
};

/// Runs draws 0..n-1 of member m from seed.
FamilyMcSummary run_family_mc(const FamilyMember& m, int n, std::uint64_t seed);

/// One Markdown line per summary, with a header.
std::string family_mc_markdown(const std::vector<FamilyMcSummary>& s, std::uint64_t seed);

}  // namespace aquaservo::plant_sim
