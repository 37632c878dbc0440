#include "aquaservo/plant_sim/pil_run.h"

#include <unistd.h>

#include "aquaservo/core/model.h"
#include "aquaservo/hal/converters.h"

namespace aquaservo::plant_sim {

namespace {

bool same(const hal::AdcScale& a, const hal::AdcScale& b) {
  return a.metres_per_count == b.metres_per_count && a.offset_m == b.offset_m &&
         a.min_code == b.min_code && a.max_code == b.max_code;
}

bool same(const hal::DacScale& a, const hal::DacScale& b) {
  return a.counts_per_volt == b.counts_per_volt && a.zero_code == b.zero_code &&
         a.min_code == b.min_code && a.max_code == b.max_code;
}

}  // namespace

bool PilTarget::open(const PilLink& link, bool icount, std::string& err) {
  std::string device = link.path;
  if (link.kind == PilLink::Kind::kQemu) {
    if (::access(link.path.c_str(), R_OK) != 0) {
      err = "--pil: cannot read the image " + link.path;
      return false;
    }
    qemu_ = std::make_unique<QemuProcess>();
    std::vector<std::string> extra;
    if (icount) extra = {"-icount", "shift=0"};
    if (!qemu_->start(link.qemu_binary, link.path, extra, link.connect_timeout_ms, err))
      return false;
    device = qemu_->pty();
  }
  if (!serial_.open(device, err)) return false;
  session_ = std::make_unique<PilSession>(serial_, link.reply_timeout_ms);
  if (!session_->hello(hello_, link.connect_timeout_ms)) {
    err = session_->error() + " on " + device;
    return false;
  }
  return true;
}

PilResult run_pil(const RunSpec& spec, const PilLink& link) {
  PilResult result;
  PilTarget target;
  if (!target.open(link, false, result.error)) return result;

  const hal::AdcScale adc = adc_scale_for(spec.converters);
  const hal::DacScale dac = dac_scale_for(spec.converters);
  if (!same(target.hello().adc, adc) || !same(target.hello().dac, dac)) {
    result.error =
        "the target's converters differ from this run's --adc-bits/--dac-bits "
        "(the QEMU board has the ideal converters: leave both at 0)";
    return result;
  }
  const core::ControllerConfig cfg = controller_config(spec);
  PilSession& session = target.session();
  if (!session.configure(cfg)) {
    result.error = session.error();
    return result;
  }

  Plant plant(scaled(core::kNominalPlant, spec.scales), core::kControlPeriodS);
  plant.reset_at_rest(targets(spec.scenario).start_m);
  SensorModel sensors(spec.converters);
  result.trace.rows.reserve(static_cast<std::size_t>(spec.ticks) + 1);
  for (std::int64_t k = 0; k <= spec.ticks; ++k) {
    const auto x = plant.state();
    const hal::SensorSample s = sensors.sample(plant);
    protocol::CommandReply c{};
    if (!session.sample(static_cast<std::uint32_t>(k), s, c)) {
      result.error = session.error() + " (tick " + std::to_string(k) + ")";
      return result;
    }
    TraceRow row{};
    row.t_s = static_cast<double>(k) * core::kControlPeriodS;
    row.r_m = static_cast<double>(cfg.setpoint_m);
    row.y_m = static_cast<double>(hal::counts_to_metres(s.position_code, adc));
    for (int i = 0; i < 3; ++i) {
      row.x[i] = x(i, 0);
      row.xh[i] = static_cast<double>(c.estimate[i]);
    }
    // The loop enables the valve on every healthy tick and disables it on
    // a fault, as the host_sim backend's applied_volts() models.
    row.u_v = c.fault == 0 ? hal::counts_to_volts(c.valve_code, dac) : 0.0;
    row.valve_code = c.valve_code;
    result.trace.rows.push_back(row);
    plant.advance(row.u_v);
  }
  result.ok = true;
  return result;
}

}  // namespace aquaservo::plant_sim
