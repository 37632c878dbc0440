#include "aquaservo/plant_sim/identify_pil.h"

#include <cmath>
#include <memory>

#include "aquaservo/hal/converters.h"
#include "aquaservo/plant_sim/sensors.h"

namespace aquaservo::plant_sim {

namespace {

// The board's code nearest to y_m, kept inside its codes (the warm-up
// tick's sample; it only has to be a valid code at the hold position).
std::int32_t code_at(double y_m, const hal::AdcScale& adc) {
  const double c = std::nearbyint((y_m - static_cast<double>(adc.offset_m)) /
                                  static_cast<double>(adc.metres_per_count));
  return static_cast<std::int32_t>(std::fmin(std::fmax(c, adc.min_code), adc.max_code));
}

}  // namespace

IdentPilResult run_identification_pil(const IdentRunSpec& spec, const PilLink& link) {
  IdentPilResult result;
  if (!ident::valid(spec.ident)) {
    result.refused = true;
    result.error = "the experiment settings do not validate";
    return result;
  }
  // QEMU under -icount: the supervised ticks' compute times are then
  // instruction counts, not host wall time, so a descheduled QEMU process
  // cannot trip the overrun monitor (it did, on a loaded host, without).
  PilTarget target;
  if (!target.open(link, true, result.error)) return result;
  const hal::AdcScale& adc = target.hello().adc;
  const hal::DacScale& dac = target.hello().dac;
  // The QEMU board has the simulator's converters: sampled exactly as in
  // run_identification(). A real board reports its own: sampled into them.
  const bool same_converters = adc == adc_scale_for(spec.converters) && dac == dac_scale_for(spec.converters);
  if (!same_converters && (spec.converters.adc_bits != 0 || spec.converters.dac_bits != 0)) {
    result.refused = true;
    result.error = "the target's converters differ from the run's; leave the converter resolution at the board's";
    return result;
  }

  PilSession& session = target.session();
  const auto failed = [&](const std::string& where) {
    result.error = target.annotate(session.error() + where);
    return result;
  };
  const protocol::MonitorWire watch{supervisor::Monitor::kLinkTimeout, true,
                                    supervisor::Reaction::kDisable, 0.0f, kPilLinkTimeoutTicks};
  protocol::TickReply t{};
  const hal::SensorSample at_hold{code_at(spec.ident.hold_m, adc), 0.0f, 0.0f, false};
  if (!session.link_mode() || !session.monitor_set(watch) || !session.configure(core::ControllerConfig{}) ||
      !session.tick({0, at_hold, supervisor::ControlWord::kRequestDisabled, true, false, 0.0f}, t))
    return failed("");
  if (!session.ident_start({spec.ident})) {
    // The board's own limits (its soft limits, where the axis is) decide.
    result.refused = session.error().find("refused the identification start") != std::string::npos;
    return failed("");
  }

  const std::unique_ptr<PlantModel> plant = make_ident_plant(spec);
  SensorModel sensors = same_converters ? SensorModel(spec.converters) : SensorModel(spec.converters, adc);
  result.trace.rows.reserve(static_cast<std::size_t>(spec.ident.duration_ticks) + 1);
  for (std::uint32_t k = 0; k <= spec.ident.duration_ticks; ++k) {
    const auto x = plant->state();
    const hal::SensorSample s = sensors.sample(*plant);
    if (!session.tick({k + 1, s, supervisor::ControlWord::kRequestActive, true, false, 0.0f}, t))
      return failed(" (tick " + std::to_string(k) + ")");
    TraceRow row{};
    row.t_s = tick_time_s(k);
    row.r_m = static_cast<double>(spec.ident.hold_m);
    row.y_m = static_cast<double>(hal::counts_to_metres(s.position_code, adc));
    for (int i = 0; i < 3; ++i) row.x[i] = x(i, 0);
    // The valve card sees the code only while the enable is on.
    row.u_v = t.valve_enabled ? hal::counts_to_volts(t.valve_code, dac) : 0.0;
    row.valve_code = t.valve_code;
    result.trace.rows.push_back(row);
    plant->advance(row.u_v);
  }
  // Hand the request back lowered (the board holds it lowered after the
  // end until the master's is), then read the board's account.
  protocol::DeviceStatus st{};
  if (!session.control(supervisor::ControlWord::kRequestDisabled, st) || !session.ident_get(result.target))
    return failed("");
  using P = protocol::IdentPhase;
  result.final_state = result.target.phase == P::kDone ? ident::IdentState::kDone
                       : result.target.phase == P::kRunning ? ident::IdentState::kRunning
                                                            : ident::IdentState::kSoftLimit;
  result.ok = true;
  return result;
}

}  // namespace aquaservo::plant_sim
