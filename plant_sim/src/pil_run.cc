#include "aquaservo/plant_sim/pil_run.h"

#include <cmath>
#include <cstdint>

#include "aquaservo/core/model.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/plant_sim/pil_image.h"

namespace aquaservo::plant_sim {

namespace {

// The host's side of the board's converters. When the board reports the
// converters this run simulates (the QEMU board and the defaults), the run's
// own SensorModel samples the plant, exactly as in run_sil(). A real board on
// --serial reports its own scaling; with --adc-bits/--dac-bits left at 0 the
// plant is then sampled into that board's codes: nearest code, seeded noise,
// no clamping (an out-of-range code is the board's to reject).
class PilSensors {
 public:
  PilSensors(const ConverterOptions& o, const hal::AdcScale& board_adc, bool board_scaling)
      : model_(o), adc_(board_adc), board_(board_scaling), noise_std_m_(o.noise_std_m),
        noise_(o.seed) {}

  hal::SensorSample sample(const Plant& plant) {
    if (!board_) return model_.sample(plant);
    double y_m = plant.position_m();
    if (noise_std_m_ > 0.0) y_m += noise_std_m_ * noise_.normal();
    const double code = std::nearbyint((y_m - static_cast<double>(adc_.offset_m)) /
                                       static_cast<double>(adc_.metres_per_count));
    const double lo = INT32_MIN, hi = INT32_MAX;
    const auto& x = plant.state();
    return {static_cast<std::int32_t>(code < lo ? lo : (code > hi ? hi : code)),
            static_cast<float>(x(1, 0)), static_cast<float>(x(2, 0)), true};
  }

 private:
  SensorModel model_;
  hal::AdcScale adc_;
  bool board_;
  double noise_std_m_;
  GaussianNoise noise_;
};

}  // namespace

bool PilTarget::open(const PilLink& link, bool icount, std::string& err) {
  std::string device = link.path;
  if (link.kind == PilLink::Kind::kQemu) {
    std::string why;
    if (!check_arm_elf(link.path, why)) {
      err = "--pil: cannot read the image: " + why;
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

  const hal::AdcScale& adc = target.hello().adc;
  const hal::DacScale& dac = target.hello().dac;
  const bool same_converters =
      adc == adc_scale_for(spec.converters) && dac == dac_scale_for(spec.converters);
  const bool defaults = spec.converters.adc_bits == 0 && spec.converters.dac_bits == 0;
  if (!same_converters && !defaults) {
    result.error =
        "--adc-bits/--dac-bits differ from the target's own converters "
        "(leave both at 0 to use the board's)";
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
  PilSensors sensors(spec.converters, adc, !same_converters);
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
