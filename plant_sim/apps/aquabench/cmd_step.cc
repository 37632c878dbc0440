// aquabench step: nanoseconds per control step and per plant period.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "aquaservo/core/controller.h"
#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/plant.h"
#include "commands.h"
#include "keep.h"
#include "report.h"

namespace aquaservo::aquabench {
namespace {

constexpr int kBatches = 31;
constexpr std::size_t kInputs = 4096;  // power of two: index by mask

// Median over kBatches of the per-call time of `iterations` calls of body(i).
template <class Body>
Spread time_batches(std::uint64_t iterations, Body body) {
  using Clock = std::chrono::steady_clock;
  for (std::uint64_t i = 0; i < iterations; ++i) body(i);  // warm caches and predictors
  std::vector<double> ns;
  for (int b = 0; b < kBatches; ++b) {
    const auto t0 = Clock::now();
    for (std::uint64_t i = 0; i < iterations; ++i) body(i);
    const auto t1 = Clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() /
                 static_cast<double>(iterations));
  }
  return spread_of(std::move(ns));
}

// Positions and rates of a slow 0.2 mm oscillation around the setpoint:
// the step stays out of saturation and sees changing inputs.
std::vector<core::Measurement<float>> inputs() {
  std::vector<core::Measurement<float>> in(kInputs);
  for (std::size_t i = 0; i < kInputs; ++i) {
    const double w = 2.0 * 3.14159265358979323846 * 5.0, t = static_cast<double>(i) * 1e-3;
    in[i] = {static_cast<float>(0.28 + 2e-4 * std::sin(w * t)),
             static_cast<float>(2e-4 * w * std::cos(w * t)),
             static_cast<float>(-2e-4 * w * w * std::sin(w * t))};
  }
  return in;
}

}  // namespace

cli::Command step_command(StepOptions& o) {
  return {"aquabench step", "nanoseconds per control step per estimator and per plant period "
          "(median of 31 batches of N steps, with p10/p90)", {
      cli::integer("--iterations", "N", "steps per batch", o.iterations, 1000, 100000000,
                   "calls timed per batch"),
      cli::output("--json", o.json_path, "results as JSON", cli::kStdoutAllowed),
  }, ""};
}

int cmd_step(int argc, char** argv) {
  StepOptions o;
  if (!cli::parse(step_command(o), argc, argv)) return 0;
  const std::uint64_t iterations = o.iterations;
  const std::string& json_path = o.json_path;
  const Machine machine = this_machine();
  std::printf("aquabench step: median of %d batches of %llu calls, ns per call; %s\n", kBatches,
              static_cast<unsigned long long>(iterations), describe(machine).c_str());
  std::printf("  %-16s %9s %9s %9s\n", "", "median", "p10", "p90");

  const std::vector<core::Measurement<float>> in = inputs();
  const std::pair<const char*, core::Estimator> estimators[] = {
      {"observer", core::Estimator::kObserver},
      {"measured", core::Estimator::kMeasured},
      {"differentiator", core::Estimator::kDifferentiator}};
  std::string json = "{\n  \"machine\": " + json_machine(machine) +
                     ",\n  \"iterations\": " + std::to_string(iterations) +
                     ", \"batches\": " + std::to_string(kBatches) + ",\n  \"step_ns\": {";
  for (std::size_t e = 0; e < 3; ++e) {
    core::ControllerConfig cfg{};
    cfg.estimator = estimators[e].second;
    core::Controller<float> controller(cfg);
    const Spread s = time_batches(iterations, [&](std::uint64_t i) {
      const core::Command<float> cmd = controller.step(in[i & (kInputs - 1)]);
      keep(cmd.valve_v);
    });
    std::printf("  %-16s %9.2f %9.2f %9.2f\n", estimators[e].first, s.median, s.p10, s.p90);
    json += std::string(e ? ", " : "") + "\"" + estimators[e].first + "\": " + json_spread(s);
  }
  plant_sim::Plant plant(core::kNominalPlant, core::kControlPeriodS);
  plant.reset_at_rest(0.28);
  const Spread p = time_batches(iterations, [&](std::uint64_t i) {
    // Alternating +-1 V keeps the state bounded and changing.
    plant.advance((i & 1) != 0 ? 1.0 : -1.0);
    keep(plant.position_m());
  });
  std::printf("  %-16s %9.2f %9.2f %9.2f\n", "plant period", p.median, p.p10, p.p90);
  json += "},\n  \"plant_period_ns\": " + json_spread(p) + "\n}\n";
  if (!json_path.empty()) cli::write_output("--json", json_path, json);
  return 0;
}

}  // namespace aquaservo::aquabench
