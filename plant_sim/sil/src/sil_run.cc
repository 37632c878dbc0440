#include "aquaservo/plant_sim/sil_run.h"

#include <stdexcept>

#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/params/axis.h"

namespace aquaservo::plant_sim {

Trace run_sil(const RunSpec& spec) {
  const core::ControllerConfig cfg = controller_config(spec);
  // With a parameter set, the simulated plant is the set's (a valve wired
  // reversed is a plant with the opposite gain sign).
  core::PlantParams nominal = core::kNominalPlant;
  if (spec.axis) {
    nominal = params::plant_of(*spec.axis);
    nominal.kqa_mps_per_v *= spec.axis->valve_sign;
  }
  Plant plant(scaled(nominal, spec.scales), core::kControlPeriodS);
  plant.reset_at_rest(targets(spec.scenario).start_m);
  hal::HostSimBackend backend(plant, spec.converters);
  loop::ControlLoop<hal::HostSimBackend> control(backend);
  core::ConfigError err = core::ConfigError::kOk;
  if (spec.axis) {
    const params::Applied a = params::apply(*spec.axis, cfg);
    if (!a.check.ok())
      throw std::invalid_argument(std::string("run_sil: design refused: ") + params::describe(a.check.code));
    // The simulator's converter stands in for the sensor: its scale, not the set's.
    loop::Axis axis = a.axis;
    axis.sensor_scale_given = false;
    err = control.configure(a.config, a.gains, axis);
  } else {
    err = control.configure(cfg);
  }
  if (err != core::ConfigError::kOk)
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
