#include "aquaservo/plant_sim/sil_run.h"

#include <stdexcept>

#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/plant_sim/fault_injector.h"

namespace aquaservo::plant_sim {

Trace run_sil(const RunSpec& spec) {
  const core::ControllerConfig cfg = controller_config(spec);
  Plant plant(scaled(core::kNominalPlant, spec.scales), core::kControlPeriodS);
  plant.reset_at_rest(targets(spec.scenario).start_m);
  hal::HostSimBackend backend(plant, spec.converters);
  FaultInjector faults(spec.faults, backend.position_scale(), spec.fault_seed);
  if (spec.supervised) backend.set_faults(&faults);
  loop::ControlLoop<hal::HostSimBackend> control(backend);
  if (control.configure(cfg) != core::ConfigError::kOk)
    throw std::invalid_argument("run_sil: the run's controller configuration does not validate");
  if (spec.supervised && !control.supervisor().configure(spec.supervisor))
    throw std::invalid_argument("run_sil: the run's supervisor configuration does not validate");
  if (!spec.supervised && !spec.faults.empty())
    throw std::invalid_argument("run_sil: fault injection needs a supervised run");

  Trace trace;
  trace.rows.reserve(static_cast<std::size_t>(spec.ticks) + 1);
  for (std::int64_t k = 0; k <= spec.ticks; ++k) {
    const auto x = plant.state();
    TraceRow row{};
    row.r_m = static_cast<double>(cfg.setpoint_m);
    if (spec.supervised) {
      // The scenario's master: ACTIVE, the setpoint as heartbeat every tick.
      faults.begin_tick(k);
      const bool talking = !faults.link_silent();
      const bool back = spec.return_tick >= 0 && k >= spec.return_tick;
      const float r_m = back ? static_cast<float>(targets(spec.scenario).start_m) : cfg.setpoint_m;
      const supervisor::TickOutputs out = control.tick(loop::MasterInputs{
          supervisor::ControlWord::kRequestActive, talking, talking, r_m, 0});
      row.r_m = static_cast<double>(out.setpoint_m);
      row.state = static_cast<std::uint8_t>(out.state);
      row.status_word = out.status_word;
      row.fault_taken = static_cast<std::uint8_t>(out.fault_taken);
    } else {
      control.tick();
    }
    const auto& cmd = control.last_command();
    row.t_s = static_cast<double>(k) * core::kControlPeriodS;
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
