// aquabench sim: lockstep simulation speed (as fast as the CPU goes).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/nonlinear_plant.h"
#include "aquaservo/plant_sim/noise.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "commands.h"
#include "keep.h"
#include "report.h"

namespace aquaservo::aquabench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kRepeats = 21;
constexpr int kBatchRuns = 1000;
constexpr std::int64_t kOneSecondTicks = 1000;

double wall_ms(Clock::time_point t0, Clock::time_point t1) {
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

// Wall time of one full 1 s scenario run (trace recording included). The
// nonlinear plant's parameters are calibrated once, outside the timing.
Spread scenario_ms(plant_sim::Scenario s, const plant_sim::CylinderParams* nonlinear = nullptr) {
  plant_sim::RunSpec spec;
  spec.scenario = s;
  spec.ticks = kOneSecondTicks;
  if (nonlinear != nullptr) {
    spec.plant = plant_sim::PlantKind::kNonlinear;
    spec.cylinder_given = true;
    spec.cylinder = *nonlinear;
  }
  std::vector<double> ms;
  for (int r = 0; r <= kRepeats; ++r) {
    const auto t0 = Clock::now();
    const plant_sim::Trace trace = plant_sim::run_sil(spec);
    const auto t1 = Clock::now();
    keep(trace.rows.back().u_v);
    if (r > 0) ms.push_back(wall_ms(t0, t1));  // run 0 warms caches
  }
  return spread_of(std::move(ms));
}

// One varied run: scenario, estimator, design, Kp, wn and Kqa errors drawn
// from the seeded stream (ranges well inside the validated limits).
plant_sim::RunSpec varied(plant_sim::GaussianNoise& rng) {
  plant_sim::RunSpec spec;
  spec.scenario = rng.uniform() < 0.5 ? plant_sim::Scenario::kShort : plant_sim::Scenario::kLong;
  spec.controller.estimator = static_cast<core::Estimator>(static_cast<int>(rng.uniform() * 3));
  spec.controller.design = rng.uniform() < 0.5 ? core::Design::kPaper : core::Design::kDiscrete;
  spec.controller.kp_v_per_m = static_cast<float>(1000.0 + 4000.0 * rng.uniform());
  spec.scales.wn = 0.8 + 0.4 * rng.uniform();
  spec.scales.kqa = 0.8 + 0.4 * rng.uniform();
  return spec;
}

}  // namespace

cli::Command sim_command(SimOptions& o) {
  return {"aquabench sim", "lockstep simulation speed: 1 s short/long scenarios, a batch of 1000 varied runs", {
      cli::integer("--seed", "S", "", o.seed, 0, UINT64_MAX, "seed of the varied batch (logged)"),
      cli::output("--json", o.json_path, "results as JSON", cli::kStdoutAllowed),
  }, ""};
}

int cmd_sim(int argc, char** argv) {
  SimOptions o;
  if (!cli::parse(sim_command(o), argc, argv)) return 0;
  const std::uint64_t seed = o.seed;
  const std::string& json_path = o.json_path;
  const Machine machine = this_machine();
  std::printf("aquabench sim: lockstep, %s\n", describe(machine).c_str());
  const Spread short_ms = scenario_ms(plant_sim::Scenario::kShort);
  const Spread long_ms = scenario_ms(plant_sim::Scenario::kLong);
  std::printf("  1 s scenario wall ms (median of %d, p10..p90): short %.4f (%.4f..%.4f), "
              "long %.4f (%.4f..%.4f)\n",
              kRepeats, short_ms.median, short_ms.p10, short_ms.p90, long_ms.median, long_ms.p10,
              long_ms.p90);
  const double speed = 2.0 / ((short_ms.median + long_ms.median) / 1000.0);
  std::printf("  simulated seconds per wall second: %.0f\n", speed);
  const plant_sim::CylinderParams cyl = plant_sim::nonlinear_defaults();
  const Spread nl_short_ms = scenario_ms(plant_sim::Scenario::kShort, &cyl);
  const Spread nl_long_ms = scenario_ms(plant_sim::Scenario::kLong, &cyl);
  const double nl_speed = 2.0 / ((nl_short_ms.median + nl_long_ms.median) / 1000.0);
  std::printf("  nonlinear plant (RK4, %d sub-steps/tick): 1 s scenario wall ms short %.4f (%.4f..%.4f), "
              "long %.4f (%.4f..%.4f); %.0f simulated s per wall s, %.1fx the linear plant's cost\n",
              plant_sim::kDefaultNonlinearSubsteps, nl_short_ms.median, nl_short_ms.p10,
              nl_short_ms.p90, nl_long_ms.median, nl_long_ms.p10, nl_long_ms.p90, nl_speed,
              speed / nl_speed);

  plant_sim::GaussianNoise rng(seed);
  std::vector<plant_sim::RunSpec> specs;
  for (int i = 0; i < kBatchRuns; ++i) specs.push_back(varied(rng));
  double sink = 0;
  const auto t0 = Clock::now();
  for (const plant_sim::RunSpec& spec : specs) sink += plant_sim::run_sil(spec).rows.back().u_v;
  const auto t1 = Clock::now();
  keep(sink);
  const double batch_s = wall_ms(t0, t1) / 1000.0;
  const double runs_per_s = kBatchRuns / batch_s;
  std::printf("  batch: %d runs of 0.6 s (seed %llu): %.3f s wall, %.0f runs per second\n",
              kBatchRuns, static_cast<unsigned long long>(seed), batch_s, runs_per_s);

  const std::string json =
      "{\n  \"machine\": " + json_machine(machine) +
      ",\n  \"scenario_wall_ms\": {\"short\": " + json_number(short_ms.median) +
      ", \"long\": " + json_number(long_ms.median) + "}" +
      ",\n  \"scenario_wall_ms_spread\": {\"short\": " + json_spread(short_ms) +
      ", \"long\": " + json_spread(long_ms) + "}" +
      ",\n  \"sim_seconds_per_wall_second\": " + json_number(speed) +
      ",\n  \"nonlinear_scenario_wall_ms\": {\"short\": " + json_number(nl_short_ms.median) +
      ", \"long\": " + json_number(nl_long_ms.median) + "}" +
      ",\n  \"nonlinear_sim_seconds_per_wall_second\": " + json_number(nl_speed) +
      ",\n  \"batch_runs_per_second\": " + json_number(runs_per_s) +
      ",\n  \"batch_runs\": " + std::to_string(kBatchRuns) +
      ", \"batch_seed\": " + std::to_string(seed) + "\n}\n";
  if (!json_path.empty()) cli::write_output("--json", json_path, json);
  return 0;
}

}  // namespace aquaservo::aquabench
