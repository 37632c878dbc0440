// The paper's test trajectories and a run's full specification.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "aquaservo/core/config.h"
#include "aquaservo/params/param_set.h"
#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/cylinder.h"
#include "aquaservo/plant_sim/plant.h"
#include "aquaservo/plant_sim/fault_spec.h"
#include "aquaservo/plant_sim/sensors.h"
#include "aquaservo/plant_sim/setpoint.h"
#include "aquaservo/supervisor/defaults.h"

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

/// Which plant model a run drives.
enum class PlantKind : std::uint8_t {
  kLinear,     ///< the paper's third-order model (default; every paper result)
  kNonlinear,  ///< the valve-cylinder model of docs/nonlinear_model.md
};

/// One step of a scripted master (supervised runs, scenario_master.h):
/// from tick from_tick on, the master sends control_word and setpoint_m
/// every tick (a fault reset is a step with the bit followed by one without).
struct MasterStep {
  std::int64_t from_tick;     ///< first tick of the step
  std::uint16_t control_word; ///< supervisor::ControlWord bits
  float setpoint_m;           ///< setpoint sent with it, metres
};

/// The scalar the SIL loop runs in (aquasim run --arithmetic, issue 20).
enum class Arithmetic : std::uint8_t {
  kFloat = 0,  ///< float, as the M4F image (default; the golden hashes)
  kFixed,      ///< loop::StepFixed, as an FPU-less image
  kDouble,     ///< double: the host reference for both others
};

/// Everything that defines one closed-loop run.
struct RunSpec {
  Scenario scenario = Scenario::kShort;
  core::ControllerConfig controller{};  ///< setpoint_m is overwritten from the scenario
  SetpointSpec setpoint{};  ///< kScenario (default): the scenario's step
  PlantScales scales{};  ///< linear plant only
  PlantKind plant = PlantKind::kLinear;
  bool cylinder_given = false;  ///< false: nonlinear_defaults() (nonlinear plant only)
  CylinderParams cylinder{};    ///< used when cylinder_given
  bool design_plant_given = false;  ///< false: gains from the compiled-in nominal design
  core::PlantParams design_plant{};  ///< plant the gains are designed for (e.g. identified)
  ConverterOptions converters{};
  std::int64_t ticks = 600;  ///< rows k = 0..ticks (0.6 s at 1 kHz)
  /// A parameter set (aquasim run --params): the controller is designed and
  /// checked from it (params::check_design), the simulated plant is its
  /// plant times `scales`, its valve limit, sign, stroke and soft limits
  /// apply (the sensors span the stroke: converters_of(); the supervisor
  /// watches it: supervisor_of(), sil_run.h).
  /// Empty: the compiled-in design and the paper's plant.
  std::optional<params::ParamSet> axis;
  /// Run the device state machine and monitors (docs/supervisor.md): the
  /// scenario's master requests ACTIVE and sends the setpoint every tick.
  /// false (default): the unsupervised loop, as the golden hashes pin it.
  bool supervised = false;
  supervisor::SupervisorConfig supervisor = supervisor::default_config();  ///< when supervised
  std::vector<FaultSpec> faults;  ///< injections (supervised runs only)
  std::uint64_t fault_seed = 1;   ///< noise-burst seed (logged by the caller)
  std::int64_t return_tick = -1;  ///< supervised: from this tick the master commands the start position (-1: never)
  /// Supervised: the master's script, steps in increasing from_tick; empty
  /// (default): it requests ACTIVE on the run's setpoint from tick 0.
  std::vector<MasterStep> master_script;
  Arithmetic arithmetic = Arithmetic::kFloat;  ///< the loop's scalar (issue 20)
};

/// Where the plant starts at rest and where the run's reference ends.
constexpr StepTargets run_targets(const RunSpec& spec) {
  const SetpointSpec& s = spec.setpoint;
  switch (s.kind) {
    case SetpointKind::kScenario: return targets(spec.scenario);
    case SetpointKind::kStep: return {s.start_m, s.target_m};
    case SetpointKind::kMove:
      return {s.start_m, s.moves.empty() ? s.target_m : static_cast<double>(s.moves.back().target_m)};
    case SetpointKind::kSine: return {s.start_m, s.start_m};
    case SetpointKind::kTrajectory: break;
  }
  return {s.start_m, s.trajectory.empty() ? s.start_m : s.trajectory.back().r_m};
}

/// The controller configuration the run applies: the setpoint is the
/// scenario's or the plain step's target; for a profiled or streamed
/// reference the loop holds the start until the reference moves.
constexpr core::ControllerConfig controller_config(const RunSpec& spec) {
  core::ControllerConfig c = spec.controller;
  const SetpointKind k = spec.setpoint.kind;
  c.setpoint_m = static_cast<float>(k == SetpointKind::kScenario || k == SetpointKind::kStep
                                        ? run_targets(spec).setpoint_m
                                        : spec.setpoint.start_m);
  return c;
}

}  // namespace aquaservo::plant_sim
