#include "aquaservo/plant_sim/sil_run.h"

#include <stdexcept>

#include "aquaservo/core/gains.h"
#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/plant_sim/plant_factory.h"

namespace aquaservo::plant_sim {

Trace run_sil(const RunSpec& spec) {
  const core::ControllerConfig cfg = controller_config(spec);
  const std::unique_ptr<PlantModel> owned = make_plant(spec);
  PlantModel& plant = *owned;
  hal::HostSimBackend backend(plant, spec.converters);
  loop::ControlLoop<hal::HostSimBackend> control(backend);
  const core::DesignTables design =
      spec.design_plant_given ? core::make_design(spec.design_plant, core::kControlPeriodS)
                              : core::kDesign;
  if (!design.ok) throw std::invalid_argument("run_sil: the design for the given plant failed");
  if (control.configure(cfg, design) != core::ConfigError::kOk)
    throw std::invalid_argument("run_sil: the run's controller configuration does not validate");

  Trace trace;
  trace.rows.reserve(static_cast<std::size_t>(spec.ticks) + 1);
  for (std::int64_t k = 0; k <= spec.ticks; ++k) {
    const auto x = plant.state();
    control.tick();
    const auto& cmd = control.last_command();
    TraceRow row{};
    row.t_s = static_cast<double>(k) * core::kControlPeriodS;
    row.r_m = static_cast<double>(cfg.setpoint_m);
    row.y_m = static_cast<double>(control.last_measurement().position_m);
    for (int i = 0; i < 3; ++i) {
      row.x[i] = x(i, 0);
      row.xh[i] = static_cast<double>(cmd.estimate(i, 0));
    }
    row.u_v = backend.applied_volts();
    row.valve_code = backend.valve_code();
    trace.rows.push_back(row);
    backend.advance();
  }
  return trace;
}

}  // namespace aquaservo::plant_sim
