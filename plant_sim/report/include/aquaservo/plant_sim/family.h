// The data-sheet family (docs/cylinders, issue 18): each cylinder's file
// read, its default design checked with the valve and the 1-tick delay,
// and its profiled moves and step run on the nonlinear plant with the
// valve's spool, the set's sensor noise (seeded) and its observer. Shared
// by `aquasim family` (the committed table, docs/cylinders/family.md) and
// test_family_runs, so that the table and the test judge the same runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/loop_check.h"
#include "aquaservo/plant_sim/param_file.h"
#include "aquaservo/plant_sim/scenario.h"

namespace aquaservo::plant_sim {

/// Seed of the sensor noise of every family run (logged by the callers).
inline constexpr std::uint64_t kFamilySeed = 18;
/// Sensor noise of the family runs when the set states none, m rms.
inline constexpr double kFamilyNoiseM = 5e-6;

/// One file of the family.
struct FamilyMember {
  std::string name;      ///< file name without ".params"
  ParamFileResult file;  ///< as read
};

/// Reads every *.params file of dir, sorted by name; false with why (one
/// line) when the directory cannot be listed or a file does not read.
bool read_family(const std::string& dir, std::vector<FamilyMember>& out, std::string& why);

/// What one run of a family member is: a profiled move or a plain step of
/// a fraction of the stroke, from 25 % of the stroke.
struct FamilyRunKind {
  double fraction;  ///< of the stroke
  bool step;        ///< plain step (the paper's law, supervised) instead of a profiled move
};

/// The runs the family is judged by: moves of 5 % and 50 %, a step of 1 %.
inline constexpr FamilyRunKind kFamilyRuns[3] = {{0.05, false}, {0.5, false}, {0.01, true}};

/// One run judged (move_metrics over the whole run, the tail is its last 20 %).
struct FamilyRun {
  double start_m = 0.0;
  double target_m = 0.0;
  bool step = false;
  double settle_s = 0.0;      ///< move_metrics move_time_s; NaN when it did not settle
  double profile_s = 0.0;     ///< when the reference reached the target (a step: the first tick)
  double overshoot_pct = 0.0;
  double tail_pp_m = 0.0;     ///< position peak-to-peak over the last 20 % of the run
  double tail_max_u_v = 0.0;  ///< largest |u| there
  int faults = 0;             ///< supervisor faults taken (steps run supervised)
  unsigned first_fault = 0;   ///< its code
};

/// The RunSpec of run kind k of file f: nonlinear plant with the valve's
/// spool, noise (the set's sensor.noise_std_m, else kFamilyNoiseM) seeded
/// with seed, the set's default profile limits, the innovation monitor
/// normalised by the Kalman filter's S when the set uses it.
RunSpec family_spec(const ParamFileResult& f, const FamilyRunKind& k, std::uint64_t seed = kFamilySeed);

/// The same for set p and nonlinear cylinder cyl (a Monte Carlo draw).
RunSpec family_spec(const params::ParamSet& p, const CylinderParams& cyl, const FamilyRunKind& k,
                    std::uint64_t seed = kFamilySeed);

/// Runs family_spec() and judges it.
FamilyRun run_family(const ParamFileResult& f, const FamilyRunKind& k, std::uint64_t seed = kFamilySeed);

/// Runs spec (a family_spec()) and judges it.
FamilyRun run_family(const RunSpec& spec);

/// The family's table (Markdown): for each member the derived Kqa, wn and
/// where along the stroke, delta, the valve, the default poles and Kp, the
/// check's margins and slowest pole, and the settle times of its runs.
/// Deterministic: the same files give the same bytes.
std::string family_table_markdown(const std::vector<FamilyMember>& family);

}  // namespace aquaservo::plant_sim
