// The paper's test trajectories and a run's full specification.
#pragma once

#include <cstdint>
#include <optional>

#include "aquaservo/core/config.h"
#include "aquaservo/params/param_set.h"
#include "aquaservo/plant_sim/plant.h"
#include "aquaservo/plant_sim/sensors.h"

namespace aquaservo::plant_sim {

/// Makinen's two step tests (section 2).
enum class Scenario : std::uint8_t {
  kShort,  ///< 0.275 m -> 0.280 m
  kLong,   ///< 0.250 m -> 0.280 m
};

/// Start position and setpoint of a scenario, metres.
struct StepTargets {
  double start_m;
  double setpoint_m;
};

/// Positions of each scenario; the plant starts at rest at start_m and the
/// setpoint is setpoint_m from t = 0.
constexpr StepTargets targets(Scenario s) {
  return s == Scenario::kShort ? StepTargets{0.275, 0.280} : StepTargets{0.250, 0.280};
}

/// Everything that defines one closed-loop run.
struct RunSpec {
  Scenario scenario = Scenario::kShort;
  core::ControllerConfig controller{};  ///< setpoint_m is overwritten from the scenario
  PlantScales scales{};
  ConverterOptions converters{};
  std::int64_t ticks = 600;  ///< rows k = 0..ticks (0.6 s at 1 kHz)
  /// A parameter set (aquasim run --params): the controller is designed and
  /// checked from it (params::check_design), the simulated plant is its
  /// plant times `scales`, its valve limit, sign and soft limits apply.
  /// Empty: the compiled-in design and the paper's plant.
  std::optional<params::ParamSet> axis;
};

/// The controller configuration the run applies (setpoint from scenario).
constexpr core::ControllerConfig controller_config(const RunSpec& spec) {
  core::ControllerConfig c = spec.controller;
  c.setpoint_m = static_cast<float>(targets(spec.scenario).setpoint_m);
  return c;
}

}  // namespace aquaservo::plant_sim
