#include "run_figure.h"

#include "aquaservo/cli/numbers.h"
#include "aquaservo/plant_sim/figures.h"

namespace aquaservo::aquasim {

using cli::shortest;

std::string run_figure_title(const RunOptions& o) {
  const plant_sim::StepTargets tg = plant_sim::run_targets(o.spec);
  const plant_sim::SetpointKind kind = o.spec.setpoint.kind;
  const std::string what =
      kind == plant_sim::SetpointKind::kScenario
          ? std::string(o.spec.scenario == plant_sim::Scenario::kShort ? "Short" : "Long") + " trajectory"
      : kind == plant_sim::SetpointKind::kStep ? std::string("Step")
      : kind == plant_sim::SetpointKind::kMove ? std::string("S-curve move + feedforward")
      : kind == plant_sim::SetpointKind::kSine ? std::string("Sine")
                                               : std::string("Recorded trajectory");
  const plant_sim::SetpointSpec& sp = o.spec.setpoint;
  // A sine has no target: its amplitude, frequency and centre tell it apart.
  if (kind == plant_sim::SetpointKind::kSine)
    return "Sine " + shortest(sp.sine_amplitude_m * 1e3) + " mm, " + shortest(sp.sine_freq_hz) + " Hz around " +
           shortest(sp.start_m) + " m\n" + run_settings(o);
  return what + " " + shortest(tg.start_m) + " -> " + shortest(tg.setpoint_m) + " m\n" + run_settings(o);
}

plant_sim::Figure run_figure(const RunOptions& o, const plant_sim::Trace& trace) {
  const core::ControllerConfig& c = o.spec.controller;
  const char* est = estimator_name(c.estimator);
  const double limit_v = o.spec.axis ? o.spec.axis->valve_supply_limit_v : core::kSupplyLimitV;
  std::vector<plant_sim::Panel> panels = plant_sim::response_panels(trace, "", limit_v);
  // --observer-x0: the observer's state before its first correction at t = 0.
  const double x0[3] = {static_cast<double>(c.observer_x0_m), 0.0, 0.0};
  const bool from_x0 = c.observer_x0_given && c.estimator == core::Estimator::kObserver;
  for (auto& p : plant_sim::state_panels(trace, std::string("estimate (") + est + ")", from_x0 ? x0 : nullptr))
    panels.push_back(p);
  return {o.svg_path, run_figure_title(o), panels, {}};
}

}  // namespace aquaservo::aquasim
