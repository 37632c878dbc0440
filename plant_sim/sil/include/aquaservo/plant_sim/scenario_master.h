// The master of a supervised run (aquasim run --supervise / --fault): what
// it sends the device each tick. run_sil() hands it to the loop in-process,
// run_pil() puts it in the tick frame, so both paths drive the supervisor
// with the same inputs.
#pragma once

#include <cstdint>

#include "aquaservo/loop/supervisor_io.h"
#include "aquaservo/plant_sim/fault_injector.h"
#include "aquaservo/plant_sim/scenario.h"
#include "aquaservo/supervisor/device_state.h"

namespace aquaservo::plant_sim {

/// The scenario's master at tick k: requests ACTIVE and sends setpoint_m
/// as its heartbeat every tick (the step's target, a profiled move's
/// present target or a streamed reference's position; the start position
/// from spec.return_tick on), or follows spec.master_script; nothing is received once an
/// injected link-loss is active (faults.begin_tick(k) already called). Pure.
inline loop::MasterInputs scenario_master(const RunSpec& spec, const FaultInjector& faults,
                                          std::int64_t k, float setpoint_m) {
  const bool talking = !faults.link_silent();
  const MasterStep* step = nullptr;
  for (const MasterStep& s : spec.master_script)
    if (s.from_tick <= k) step = &s;
  if (!spec.master_script.empty()) {
    // Before the script's first step the master asks for nothing (DISABLED).
    const MasterStep none{0, supervisor::ControlWord::kRequestDisabled,
                          controller_config(spec).setpoint_m};
    const MasterStep& s = step != nullptr ? *step : none;
    return loop::MasterInputs{s.control_word, talking, talking, s.setpoint_m, 0};
  }
  const bool back = spec.return_tick >= 0 && k >= spec.return_tick;
  const float r_m = back ? static_cast<float>(run_targets(spec).start_m) : setpoint_m;
  return loop::MasterInputs{supervisor::ControlWord::kRequestActive, talking, talking, r_m, 0};
}

/// The same with the run's own setpoint (a step or the scenario's).
inline loop::MasterInputs scenario_master(const RunSpec& spec, const FaultInjector& faults,
                                          std::int64_t k) {
  return scenario_master(spec, faults, k, controller_config(spec).setpoint_m);
}

/// The trace's r of a supervised tick: the setpoint the loop followed while
/// the valve was driven (enabled); on an undriven tick (DISABLED, a DISABLE
/// reaction) the supervisor's setpoint is the measured position, which is
/// not a reference, so r keeps the last driven tick's (before any, the
/// supervisor's). The state column says what the supervisor did. held_m
/// carries the last driven reference from tick to tick (first: k == 0).
inline double supervised_reference(float setpoint_m, bool driven, bool first, double& held_m) {
  if (driven || first) held_m = static_cast<double>(setpoint_m);
  return held_m;
}

}  // namespace aquaservo::plant_sim
