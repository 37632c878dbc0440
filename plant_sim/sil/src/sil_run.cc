#include "aquaservo/plant_sim/sil_run.h"

#include <stdexcept>

#include "aquaservo/core/gains.h"
#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/params/axis.h"
#include "aquaservo/plant_sim/plant_factory.h"
#include "aquaservo/plant_sim/fault_injector.h"
#include "aquaservo/plant_sim/scenario_master.h"

namespace aquaservo::plant_sim {

namespace {

// The loop's axis limits of a parameter set (the fields apply_stroke() reads).
loop::Axis stroke_axis(const params::ParamSet& p) {
  loop::Axis a{};
  a.stroke_min_m = static_cast<float>(p.stroke_min_m);
  a.stroke_max_m = static_cast<float>(p.stroke_max_m);
  a.setpoint_min_m = static_cast<float>(p.soft_min_m);
  a.setpoint_max_m = static_cast<float>(p.soft_max_m);
  return a;
}

}  // namespace

ConverterOptions converters_of(const RunSpec& spec) {
  ConverterOptions c = spec.converters;
  if (spec.axis) {
    c.stroke_min_m = spec.axis->stroke_min_m;
    c.stroke_max_m = spec.axis->stroke_max_m;
  }
  return c;
}

supervisor::SupervisorConfig supervisor_of(const RunSpec& spec) {
  return spec.axis ? loop::with_stroke(spec.supervisor, stroke_axis(*spec.axis)) : spec.supervisor;
}

namespace {

// The run over the loop instantiated with scalar T (RunSpec::arithmetic).
template <class T>
Trace run_sil_as(const RunSpec& spec) {
  const core::ControllerConfig cfg = controller_config(spec);
  const std::unique_ptr<PlantModel> owned = make_plant(spec);
  PlantModel& plant = *owned;
  hal::HostSimBackend backend(plant, converters_of(spec));
  FaultInjector faults(spec.faults, backend.position_scale(), spec.fault_seed);
  if (spec.supervised) backend.set_faults(&faults);
  loop::ControlLoop<hal::HostSimBackend, T> control(backend);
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
    const core::DesignTables design =
        spec.design_plant_given ? core::make_design(spec.design_plant, core::kControlPeriodS)
                                : core::kDesign;
    if (!design.ok) throw std::invalid_argument("run_sil: the design for the given plant failed");
    err = control.configure(cfg, design);
  }
  if (err == core::ConfigError::kFixedRange)
    throw std::invalid_argument("run_sil: the design's bounds exceed the fixed-point format (aquasim design --arithmetic fixed)");
  if (err != core::ConfigError::kOk)
    throw std::invalid_argument("run_sil: the run's controller configuration does not validate");
  if (spec.supervised && !control.supervisor().configure(supervisor_of(spec)))
    throw std::invalid_argument("run_sil: the run's supervisor configuration does not validate");
  if (!spec.supervised && !spec.faults.empty())
    throw std::invalid_argument("run_sil: fault injection needs a supervised run");

  const SetpointSpec& sp = spec.setpoint;
  // A supervised move starts once the supervisor is ACTIVE (HOLD on the
  // way there ends any move); its master then sends the move's target.
  const bool deferred_move = spec.supervised && sp.kind == SetpointKind::kMove;
  bool move_started = !deferred_move;
  if (sp.kind == SetpointKind::kMove && !deferred_move &&
      !control.move_to(static_cast<float>(sp.target_m), sp.limits))
    throw std::invalid_argument("run_sil: the move's target or limits do not validate");
  std::size_t next_move = 0;
  const bool streamed = sp.kind == SetpointKind::kSine || sp.kind == SetpointKind::kTrajectory;
  float master_r_m = controller_config(spec).setpoint_m;  // supervised: what the master sends
  bool active = false;  // supervised: the last tick ended in ACTIVE

  double held_r_m = 0.0;  // supervised: the reference of the last driven tick
  Trace trace;
  trace.reference_rates = sp.kind != SetpointKind::kScenario && sp.kind != SetpointKind::kStep;
  trace.supervised = spec.supervised;
  trace.rows.reserve(static_cast<std::size_t>(spec.ticks) + 1);
  for (std::int64_t k = 0; k <= spec.ticks; ++k) {
    const auto x = plant.state();
    const double t_s = tick_time_s(k);
    if (streamed) {
      const core::Reference<float> ref = streamed_reference(sp, t_s);
      if (!control.set_reference(ref)) throw std::invalid_argument("run_sil: the streamed reference left the stroke");
      master_r_m = ref.position_m;
    }
    if (!move_started && active) {
      if (!control.move_to(static_cast<float>(sp.target_m), sp.limits))
        throw std::invalid_argument("run_sil: the move's target or limits do not validate");
      move_started = true;
      master_r_m = static_cast<float>(sp.target_m);
    }
    // Re-targets: at their tick, or (supervised) once the first move runs.
    for (; move_started && next_move < sp.moves.size() && sp.moves[next_move].at_tick <= k; ++next_move) {
      if (!control.move_to(sp.moves[next_move].target_m, sp.limits))
        throw std::invalid_argument("run_sil: a move of the sequence does not validate");
      master_r_m = sp.moves[next_move].target_m;
    }
    TraceRow row{};
    row.t_s = t_s;
    if (spec.supervised) {
      // The scenario's master: ACTIVE, the setpoint as heartbeat every tick.
      faults.begin_tick(k);
      const supervisor::TickOutputs out = control.tick(scenario_master(spec, faults, k, master_r_m));
      active = out.state == supervisor::DeviceState::kActive;
      row.r_m = supervised_reference(out.setpoint_m, control.valve_enabled(), k == 0, held_r_m);
      row.state = static_cast<std::uint8_t>(out.state);
      row.status_word = out.status_word;
      row.fault_taken = static_cast<std::uint8_t>(out.fault_taken);
    } else {
      control.tick();
      const core::Reference<float> ref = control.reference();
      row.r_m = static_cast<double>(ref.position_m);
      row.r_v = static_cast<double>(ref.velocity_mps);
      row.r_a = static_cast<double>(ref.accel_mps2);
    }
    const auto& cmd = control.last_command();
    row.y_m = core::scalar_to_double(control.last_measurement().position_m);
    for (int i = 0; i < 3; ++i) {
      row.x[i] = x(i, 0);
      row.xh[i] = core::scalar_to_double(cmd.estimate(i, 0));
    }
    row.u_v = backend.applied_volts();
    row.valve_code = backend.valve_code();
    trace.rows.push_back(row);
    backend.advance();
  }
  return trace;
}

}  // namespace

Trace run_sil(const RunSpec& spec) {
  switch (spec.arithmetic) {
    case Arithmetic::kFixed: return run_sil_as<loop::StepFixed>(spec);
    case Arithmetic::kDouble: return run_sil_as<double>(spec);
    case Arithmetic::kFloat: break;
  }
  return run_sil_as<float>(spec);
}

}  // namespace aquaservo::plant_sim
