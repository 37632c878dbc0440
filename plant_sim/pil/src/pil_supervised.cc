#include "aquaservo/plant_sim/pil_supervised.h"

#include <cstdint>
#include <string>

#include "aquaservo/core/model.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/loop/supervisor_io.h"
#include "aquaservo/plant_sim/end_switch_model.h"
#include "aquaservo/plant_sim/fault_injector.h"
#include "aquaservo/plant_sim/plant_factory.h"
#include "aquaservo/plant_sim/scenario_master.h"
#include "aquaservo/plant_sim/sensors.h"

namespace aquaservo::plant_sim {

std::string supervised_pil_refusal(const RunSpec& spec, const protocol::HelloReply& hello) {
  if (hello.board != protocol::BoardId::kQemuMps2An386 && hello.board != protocol::BoardId::kQemuMicrobit)
    return "--fault/--supervise with a target: the QEMU images only (a real board in link mode "
           "never enables its valve and reads back its own converters)";
  if (spec.axis || spec.design_plant_given)
    return "--fault/--supervise with a target: the compiled-in design only (no --params)";
  const SetpointKind k = spec.setpoint.kind;
  if (k == SetpointKind::kSine || k == SetpointKind::kTrajectory)
    return "--fault/--supervise with a target: steps and profiled moves (a streamed reference is SIL only)";
  return "";
}

PilResult run_pil_supervised(const RunSpec& spec, PilTarget& target) {
  PilResult result;
  result.timestamp_hz = target.hello().timestamp_hz;
  PilSession& session = target.session();
  const hal::AdcScale adc = target.hello().adc;
  const hal::DacScale dac = target.hello().dac;
  const core::ControllerConfig cfg = controller_config(spec);
  const auto failed = [&](std::string why) {
    result.error = target.annotate(std::move(why));
    return result;
  };
  // As run_sil(): the controller, then the supervisor's configuration:
  // its wide settings and every monitor (the link timeout included: the
  // link-loss fault is the master falling silent in the tick frames,
  // which the target's own link monitor must catch).
  if (!session.link_mode() || !session.configure(cfg) ||
      !session.supervisor_settings(protocol::settings_of(spec.supervisor)))
    return failed(session.error());
  for (std::size_t i = 0; i < supervisor::kMonitorCount; ++i) {
    const supervisor::MonitorConfig& m = spec.supervisor.monitors[i];
    if (!session.monitor_set({static_cast<supervisor::Monitor>(i), m.enabled, m.reaction,
                              m.threshold, m.debounce_ticks}))
      return failed(session.error());
  }

  const std::unique_ptr<PlantModel> owned = make_plant(spec);
  PlantModel& plant = *owned;
  SensorModel sensors(spec.converters);
  // The plant's end-of-stroke switches, as the host-sim backend places them.
  const EndSwitchModel switches(spec.converters.stroke_min_m, spec.converters.stroke_max_m);
  FaultInjector faults(spec.faults, adc, spec.fault_seed);
  // The loop's constructor writes the closed centre once (host-sim: the
  // injector sees that write first).
  std::int32_t written = dac.zero_code;
  std::int32_t output = faults.dac_output(written);
  float y_m = 0.0f;  // the loop's last valid measurement (zero before one)
  double held_r_m = 0.0;  // the reference of the last driven tick

  // As run_sil(): a profiled move starts once the supervisor is ACTIVE
  // (a move frame between two ticks), re-targets follow at their tick; the
  // master's tick frames then carry the move's target.
  const SetpointSpec& sp = spec.setpoint;
  bool move_started = sp.kind != SetpointKind::kMove;
  std::size_t next_move = 0;
  float master_r_m = cfg.setpoint_m;
  bool active = false;

  session.reset_slowest_reply();
  result.trace.supervised = true;
  result.trace.rows.reserve(static_cast<std::size_t>(spec.ticks) + 1);
  for (std::int64_t k = 0; k <= spec.ticks; ++k) {
    const auto x = plant.state();
    faults.begin_tick(k);
    const hal::SensorSample s = faults.sensor(sensors.sample(plant));
    const std::string at = " (tick " + std::to_string(k) + ")";
    // What a healthy board shows needs no message: the read-back equals
    // the code written, the compute time is the target's own, both end
    // switches are open (a run in which no switch trips sends what it did
    // before the switches existed, byte for byte).
    const auto stall_ns = static_cast<std::uint64_t>(faults.compute_stall_s() * 1e9);
    const hal::EndSwitches sw = switches.read(plant.position_m());
    if (output != written || stall_ns != 0 || sw.low || sw.high) {
      if (stall_ns > protocol::kMaxPlantStallNs)
        return failed("--fault overrun: a stall above 0.1 s cannot be sent to the target" + at);
      if (!session.plant_side({output != written, output, static_cast<std::uint32_t>(stall_ns), false, false,
                               sw.low, sw.high}))
        return failed(session.error() + at);
    }
    if (!move_started && active) {
      if (!session.move_to({static_cast<float>(sp.target_m), sp.limits})) return failed(session.error() + at);
      move_started = true;
      master_r_m = static_cast<float>(sp.target_m);
    }
    for (; move_started && next_move < sp.moves.size() && sp.moves[next_move].at_tick <= k; ++next_move) {
      if (!session.move_to({sp.moves[next_move].target_m, sp.limits})) return failed(session.error() + at);
      master_r_m = sp.moves[next_move].target_m;
    }
    const loop::MasterInputs m = scenario_master(spec, faults, k, master_r_m);
    protocol::TickReply r{};
    if (!session.tick({static_cast<std::uint32_t>(k), s, m.control_word, m.command_received,
                       m.setpoint_received, m.setpoint_m},
                      r))
      return failed(session.error() + at);
    if ((r.status_word & protocol::kStatusLinkLost) != 0)
      return failed("the target's link watch fired: this host paused beyond the link timeout" + at);

    TraceRow row{};
    row.t_s = tick_time_s(k);
    row.r_m = supervised_reference(r.setpoint_m, r.valve_enabled, k == 0, held_r_m);
    row.status_word = static_cast<std::uint16_t>(r.status_word & ~protocol::kStatusLinkMode);
    row.state = static_cast<std::uint8_t>(r.status_word & supervisor::StatusWord::kStateMask);
    row.fault_taken = static_cast<std::uint8_t>(r.fault_taken);
    active = row.state == static_cast<std::uint8_t>(supervisor::DeviceState::kActive);
    if (loop::sample_verdict(s, adc, cfg.estimator) == supervisor::PositionInput::kValid)
      y_m = hal::counts_to_metres(s.position_code, adc);
    row.y_m = static_cast<double>(y_m);
    for (int i = 0; i < 3; ++i) {
      row.x[i] = x(i, 0);
      row.xh[i] = static_cast<double>(r.estimate[i]);
    }
    result.compute_stamps.push_back(r.compute);
    written = r.valve_code;
    output = faults.dac_output(written);
    row.u_v = r.valve_enabled ? faults.valve_volts(hal::counts_to_volts(output, dac)) : 0.0;
    row.valve_code = written;
    result.trace.rows.push_back(row);
    if (faults.jammed()) plant.block();
    plant.advance(row.u_v);
  }
  result.slowest_reply_ms = session.slowest_reply_ms();
  protocol::DeviceStatus st{};
  if (!session.control(supervisor::ControlWord::kRequestDisabled, st)) return failed(session.error());
  result.ok = true;
  return result;
}

}  // namespace aquaservo::plant_sim
