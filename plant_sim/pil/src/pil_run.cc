#include "aquaservo/plant_sim/pil_run.h"

#include <unistd.h>

#include <bit>
#include <cstdint>

#include "aquaservo/core/model.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/loop/fixed_step.h"
#include "aquaservo/motion/generator.h"
#include "aquaservo/plant_sim/pil_image.h"
#include "aquaservo/plant_sim/pil_supervised.h"
#include "aquaservo/plant_sim/plant_factory.h"
#include "aquaservo/plant_sim/sensors.h"

namespace aquaservo::plant_sim {

bool PilTarget::open(const PilLink& link, bool icount, std::string& err) {
  std::string device = link.path;
  if (link.kind == PilLink::Kind::kQemu) {
    std::string why;
    if (!check_arm_elf(link.path, why)) {
      err = "--pil: cannot read the image: " + why;
      return false;
    }
    std::string machine = link.qemu_machine;
    if (machine.empty() && !qemu_machine_of(link.path, machine, why)) {
      err = "--pil: " + why;
      return false;
    }
    qemu_ = std::make_unique<QemuProcess>();
    qemu_->set_machine(machine);
    std::vector<std::string> extra;
    if (icount) extra = {"-icount", "shift=0"};
    if (!qemu_->start(link.qemu_binary, link.path, extra, link.connect_timeout_ms, err))
      return false;
    device = qemu_->pty();
  }
  if (!serial_.open(device, err)) return false;
  session_ = std::make_unique<PilSession>(serial_, link.reply_timeout_ms);
  if (!session_->hello(hello_, link.connect_timeout_ms)) {
    err = annotate(session_->error() + " on " + device);
    return false;
  }
  return true;
}

std::string PilTarget::annotate(std::string err) {
  if (!qemu_) return err;
  // The pty reads end-of-file a moment before the process can be reaped.
  for (int i = 0; i < 20; ++i) {
    if (!qemu_->running()) return err + " (QEMU exited)";
    ::usleep(10 * 1000);
  }
  return err;
}

namespace {

// "ADC codes 0..4095 (12 bits), DAC codes 0..4095 (12 bits)".
std::string describe(const hal::AdcScale& adc, const hal::DacScale& dac) {
  const auto span = [](std::int32_t lo, std::int32_t hi) {
    const auto n = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
    return "codes " + std::to_string(lo) + ".." + std::to_string(hi) + " (" +
           std::to_string(std::bit_width(n) - 1) + " bits)";
  };
  return "ADC " + span(adc.min_code, adc.max_code) + ", DAC " + span(dac.min_code, dac.max_code);
}

}  // namespace

PilResult run_pil(const RunSpec& spec, const PilLink& link) {
  PilResult result;
  // A run over the link configures the target with the controller config
  // only (estimator, design, Kp, p_f): the file's plant, limits, sensor,
  // valve and poles would be silently ignored, so refuse before anything
  // is started or sent. The set reaches a board with `aquasim board`.
  if (spec.axis) {
    result.refused = true;
    result.error = "--params with --pil/--serial: a run over the link configures the target with the "
                   "compiled-in design and would ignore the file; put the set on the board with "
                   "`aquasim board params-apply --params FILE` (or params-store)";
    return result;
  }
  PilTarget target;
  // Supervised: under -icount shift=0 the target's compute time is its
  // instruction count, not the host's scheduling, so the overrun monitor
  // sees what a host-sim run sees (far below the period, or the injected stall).
  if (!target.open(link, spec.supervised, result.error)) return result;

  // The image's arithmetic is its board's (app::StepScalar): fixed point
  // on the FPU-less microbit, float on every other board.
  const Arithmetic image_arithmetic =
      target.hello().board == protocol::BoardId::kQemuMicrobit ? Arithmetic::kFixed : Arithmetic::kFloat;
  if (spec.arithmetic != image_arithmetic) {
    result.refused = true;
    result.error = image_arithmetic == Arithmetic::kFixed
                       ? "--arithmetic: the target (qemu-m0 image, Cortex-M0) runs the fixed-point loop; "
                         "compare it with --arithmetic fixed"
                       : "--arithmetic fixed: the target runs the float loop (only the qemu-m0 image runs "
                         "fixed point)";
    return result;
  }
  const hal::AdcScale& adc = target.hello().adc;
  const hal::DacScale& dac = target.hello().dac;
  const bool same_converters =
      adc == adc_scale_for(spec.converters) && dac == dac_scale_for(spec.converters);
  const bool defaults = spec.converters.adc_bits == 0 && spec.converters.dac_bits == 0;
  if (!same_converters && !defaults) {
    result.refused = true;
    result.error = "--adc-bits/--dac-bits: the target's converters are " + describe(adc, dac) +
                   "; leave both at 0 to use the board's";
    return result;
  }
  const SetpointSpec& sp = spec.setpoint;
  if (sp.kind == SetpointKind::kSine || sp.kind == SetpointKind::kTrajectory) {
    result.error = "--sine and --trajectory stream the reference from the host: SIL only (no --pil/--serial)";
    result.refused = true;
    return result;
  }
  if (spec.supervised) {
    result.error = same_converters ? supervised_pil_refusal(spec, target.hello())
                                   : "--fault/--supervise with a target: the run's converters (--sensor, "
                                     "--adc-bits, --dac-bits) must be the ones the target reports, " +
                                         describe(adc, dac);
    if (!result.error.empty()) {
      result.refused = true;
      return result;
    }
    return run_pil_supervised(spec, target);
  }
  const core::ControllerConfig cfg = controller_config(spec);
  PilSession& session = target.session();
  // Link mode (explicit, in DISABLED), a link monitor longer than the
  // reply timeout (the plant is simulated here, and a loaded host may
  // pause), the configuration and the request that opens the unsupervised
  // ticks' valve gate: the samples then run the configured controller from
  // tick 0 exactly as run_sil() does.
  const protocol::MonitorWire watch{supervisor::Monitor::kLinkTimeout, true,
                                    supervisor::Reaction::kDisable, 0.0f, kPilLinkTimeoutTicks};
  protocol::DeviceStatus st{};
  if (!session.link_mode() || !session.monitor_set(watch) || !session.configure(cfg) ||
      !session.control(supervisor::ControlWord::kRequestActive, st)) {
    result.error = target.annotate(session.error());
    return result;
  }
  // The target runs the generator; this copy of the same code, fed the
  // same moves, gives the trace its reference column (it does not cross
  // the link). The CSV then equals the SIL run's byte for byte. A
  // fixed-point image runs GeneratorT<StepFixed>, paced by the position in
  // StepFixed as ControlLoop::measure() converts the code (offset + code x
  // metres per count, both scalings taken into T from float), its
  // reference reported as ControlLoop::reference() does (scalar_to_float).
  const bool fixed = image_arithmetic == Arithmetic::kFixed;
  motion::Generator reference(cfg.setpoint_m);
  motion::GeneratorT<loop::StepFixed> reference_fixed(cfg.setpoint_m);
  const auto to_fixed = [](float x) { return core::scalar_from_float<loop::StepFixed>(x); };
  const loop::StepFixed offset_fixed = to_fixed(adc.offset_m), scale_fixed = to_fixed(adc.metres_per_count);
  const auto to_float = [](loop::StepFixed x) { return core::scalar_to_float(x); };
  const auto start_move = [&](float target_m) {
    if (!session.move_to({target_m, sp.limits})) return false;
    reference.move_to(target_m, sp.limits);
    reference_fixed.move_to(target_m, sp.limits);
    return true;
  };
  if (sp.kind == SetpointKind::kMove && !start_move(static_cast<float>(sp.target_m))) {
    result.error = session.error();
    return result;
  }
  std::size_t next_move = 0;
  result.trace.reference_rates = sp.kind == SetpointKind::kMove;

  const std::unique_ptr<PlantModel> owned = make_plant(spec);
  PlantModel& plant = *owned;
  // When the board reports the converters this run simulates (the QEMU
  // board and the defaults), the plant is sampled exactly as in run_sil().
  // A real board on --serial reports its own scaling; with --adc-bits and
  // --dac-bits left at 0 the plant is then sampled into that board's codes.
  SensorModel sensors = same_converters ? SensorModel(spec.converters)
                                        : SensorModel(spec.converters, adc);
  result.trace.rows.reserve(static_cast<std::size_t>(spec.ticks) + 1);
  for (std::int64_t k = 0; k <= spec.ticks; ++k) {
    const auto x = plant.state();
    const hal::SensorSample s = sensors.sample(plant);
    for (; next_move < sp.moves.size() && sp.moves[next_move].at_tick == k; ++next_move)
      if (!start_move(sp.moves[next_move].target_m)) {
        result.error = session.error() + " (tick " + std::to_string(k) + ")";
        return result;
      }
    protocol::CommandReply c{};
    if (!session.sample(static_cast<std::uint32_t>(k), s, c)) {
      result.error = target.annotate(session.error() + " (tick " + std::to_string(k) + ")");
      return result;
    }
    TraceRow row{};
    row.t_s = tick_time_s(k);
    // The firmware paces its generator by the position it reads: the same
    // float here keeps this replica's reference the target's.
    const float y = hal::counts_to_metres(s.position_code, adc);
    core::Reference<float> ref{cfg.setpoint_m, 0.0f, 0.0f, 0.0f};
    if (sp.kind == SetpointKind::kMove && !fixed) ref = reference.step(y);
    if (sp.kind == SetpointKind::kMove && fixed) {
      const core::Reference<loop::StepFixed>& r =
          reference_fixed.step(offset_fixed + scale_fixed.times(s.position_code));
      ref = {to_float(r.position_m), to_float(r.velocity_mps), to_float(r.accel_mps2), to_float(r.jerk_mps3)};
    }
    row.r_m = static_cast<double>(ref.position_m);
    row.r_v = static_cast<double>(ref.velocity_mps);
    row.r_a = static_cast<double>(ref.accel_mps2);
    row.y_m = static_cast<double>(y);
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
  // Leave the target's valve off rather than to its link monitor.
  if (!session.control(supervisor::ControlWord::kRequestDisabled, st)) {
    result.error = target.annotate(session.error());
    return result;
  }
  result.ok = true;
  return result;
}

}  // namespace aquaservo::plant_sim
