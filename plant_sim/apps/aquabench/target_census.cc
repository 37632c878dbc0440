#include "target_census.h"

#include <algorithm>

#include "aquaservo/plant_sim/fault_spec.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/plant_sim/sensors.h"

namespace aquaservo::aquabench {
namespace {

using plant_sim::FaultKind;
using plant_sim::RunSpec;
using plant_sim::Scenario;

struct CensusRun {
  std::string name;
  RunSpec spec;
};

RunSpec supervised(Scenario sc, double duration_s) {
  RunSpec spec{};
  spec.scenario = sc;
  spec.supervised = true;
  spec.ticks = static_cast<std::int64_t>(duration_s * 1000.0 + 0.5);
  return spec;
}

// The paper's steps (601 ticks: the move and the quiet hold), the Kalman
// observer at 5 um of seeded noise, and each fault kind but the overrun
// during the long step's move (at 20 ms, 100 ms in all: the detection,
// the reaction and the fault state that follows).
std::vector<CensusRun> census_runs() {
  std::vector<CensusRun> runs;
  runs.push_back({"short step", supervised(Scenario::kShort, 0.6)});
  runs.push_back({"long step", supervised(Scenario::kLong, 0.6)});
  RunSpec kalman = supervised(Scenario::kShort, 0.6);
  kalman.converters.noise_std_m = 5e-6;
  kalman.converters.seed = 4;
  kalman.controller.observer_gain = core::ObserverGain::kKalman;
  kalman.controller.design_noise_std_m = static_cast<float>(plant_sim::design_noise_std_m(kalman.converters));
  kalman.controller.design_resolution_m = static_cast<float>(plant_sim::design_resolution_m(kalman.converters));
  runs.push_back({"kalman 5 um", kalman});
  for (const FaultKind k : plant_sim::kAllFaultKinds) {
    if (k == FaultKind::kOverrun) continue;
    RunSpec f = supervised(Scenario::kLong, 0.1);
    f.faults = {plant_sim::FaultSpec{k, 0.02, plant_sim::default_param(k)}};
    runs.push_back({"fault " + std::string(plant_sim::fault_name(k)), f});
  }
  return runs;
}

}  // namespace

TickCensus tick_census(const std::string& elf, plant_sim::Arithmetic arithmetic) {
  TickCensus c;
  std::vector<std::uint32_t> all;
  std::uint32_t worst = 0;
  for (const CensusRun& run : census_runs()) {
    plant_sim::PilLink link{plant_sim::PilLink::Kind::kQemu, elf};
    RunSpec spec = run.spec;
    spec.arithmetic = arithmetic;
    const plant_sim::PilResult r = plant_sim::run_pil(spec, link);
    if (!r.ok) {
      c.error = "census run '" + run.name + "': " + r.error;
      return c;
    }
    c.timestamp_hz = r.timestamp_hz;
    ++c.runs;
    for (std::size_t k = 0; k < r.compute_stamps.size(); ++k) {
      if (all.empty() || r.compute_stamps[k] > worst) {
        worst = r.compute_stamps[k];
        c.worst_run = run.name;
        c.worst_tick = static_cast<std::int64_t>(k);
      }
      all.push_back(r.compute_stamps[k]);
    }
  }
  if (all.empty() || c.timestamp_hz == 0) {
    c.error = "census: no supervised tick was reported";
    return c;
  }
  std::sort(all.begin(), all.end());
  c.ticks = static_cast<std::int64_t>(all.size());
  c.instructions_per_count = 1e9 / static_cast<double>(c.timestamp_hz);
  c.median_instructions = static_cast<double>(all[all.size() / 2]) * c.instructions_per_count;
  c.max_instructions = static_cast<double>(worst + 1u) * c.instructions_per_count;
  c.ok = true;
  return c;
}

}  // namespace aquaservo::aquabench
