// The parameter set over the link on the QEMU image: staging with range
// refusals, the on-board design check refusing an unstable design with its
// reason, apply only in DISABLED, store to the emulated flash (two copies),
// the boot path (kLoad) returning the stored set, and a closed-loop run on
// the applied gains.
#include <cstdio>
#include <string>

#include "aquaservo/params/design_check.h"
#include "aquaservo/params/storage.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "check.h"
#include "qemu_target.h"

using namespace aquaservo;
using protocol::ParamOp;
using protocol::ParamOutcome;

namespace {

std::uint8_t field(const char* key) { return static_cast<std::uint8_t>(params::find_field(key)); }

}  // namespace

int main(int argc, char** argv) {
  plant_sim::PilTarget target;
  if (const int rc = test::open_qemu_target(argc, argv, "test_params_qemu", false, target)) return rc;
  plant_sim::PilSession& s = target.session();
  protocol::ParamReply r{};
  protocol::ParamValue v{};
  const auto ok = [&](bool sent) {
    if (!sent) std::fprintf(stderr, "link: %s\n", s.error().c_str());
    return sent;
  };

  // Boot on an erased flash: the defaults, flagged as such (Kp is "auto",
  // the plant-relative default: 2500 V/m for the paper's plant, issue 18).
  CHECK(ok(s.param_get(field("design.kp_v_per_m"), v)));
  CHECK(v.active == params::kAuto && v.staged == params::kAuto);
  CHECK(ok(s.param_get(field("valve.bandwidth_hz"), v)) && v.active == 0.0);
  CHECK(v.source == static_cast<std::uint8_t>(params::Source::kDefaults) && v.seq == 0);

  // Range refusal names the field and the code.
  CHECK(ok(s.param_set(field("plant.wn_rad_s"), 5.0, r)));
  CHECK(r.outcome == ParamOutcome::kValueRefused && r.field == field("plant.wn_rad_s") &&
        r.detail == static_cast<std::uint8_t>(params::ParamCode::kOutOfRange));
  CHECK(ok(s.param_set(200, 1.0, r)) && r.outcome == ParamOutcome::kValueRefused &&
        r.detail == static_cast<std::uint8_t>(params::ParamCode::kUnknownField));

  // An unstable design is refused by the board's own design check.
  CHECK(ok(s.param_set(field("design.estimator"), 2.0, r)) && r.outcome == ParamOutcome::kOk);
  CHECK(ok(s.param_set(field("design.differentiator_bandwidth_rad_s"), 100.0, r)));
  CHECK(ok(s.param_command(ParamOp::kApply, r, 5000)));
  CHECK(r.outcome == ParamOutcome::kDesignRefused &&
        r.detail == static_cast<std::uint8_t>(params::DesignCode::kDifferentiatorUnstable));
  CHECK(ok(s.param_command(ParamOp::kStore, r, 5000)) && r.outcome == ParamOutcome::kDesignRefused);

  // A workable set: stored (checked), loaded back by the boot path.
  CHECK(ok(s.param_command(ParamOp::kRevert, r, 2000)) && r.outcome == ParamOutcome::kOk);
  CHECK(ok(s.param_set(field("design.kp_v_per_m"), 4000.0, r)) && r.outcome == ParamOutcome::kOk);
  CHECK(ok(s.param_set(field("plant.wn_rad_s"), 190.0, r)) && r.outcome == ParamOutcome::kOk);
  CHECK(ok(s.param_command(ParamOp::kStore, r, 5000)) && r.outcome == ParamOutcome::kOk);
  CHECK(r.source == static_cast<std::uint8_t>(params::Source::kSlot0) && r.seq == 1);
  CHECK(ok(s.param_set(field("design.kp_v_per_m"), 3000.0, r)));
  CHECK(ok(s.param_command(ParamOp::kStore, r, 5000)) && r.outcome == ParamOutcome::kOk);
  CHECK(r.source == static_cast<std::uint8_t>(params::Source::kSlot1) && r.seq == 2);
  CHECK(ok(s.param_command(ParamOp::kDefaults, r, 2000)));
  CHECK(ok(s.param_command(ParamOp::kLoad, r, 5000)) && r.outcome == ParamOutcome::kOk);
  CHECK(ok(s.param_get(field("design.kp_v_per_m"), v)));
  CHECK(v.active == 3000.0 && v.staged == 3000.0 && v.seq == 2);
  CHECK(ok(s.param_get(field("plant.wn_rad_s"), v)) && v.active == 190.0);

  // Apply in DISABLED: accepted; the loop runs on the board-designed gains
  // once the master asks for ACTIVE (link mode first, as run_pil does).
  CHECK(ok(s.link_mode()));
  CHECK(ok(s.param_command(ParamOp::kApply, r, 5000)) && r.outcome == ParamOutcome::kOk);
  // A link monitor far longer than this test's pauses, as run_pil sets it.
  const protocol::MonitorWire watch{supervisor::Monitor::kLinkTimeout, true,
                                    supervisor::Reaction::kDisable, 0.0f, plant_sim::kPilLinkTimeoutTicks};
  CHECK(ok(s.monitor_set(watch)));
  protocol::DeviceStatus st{};
  CHECK(ok(s.control(supervisor::ControlWord::kRequestActive, st)));
  hal::SensorSample sample{};
  protocol::CommandReply c{};
  sample.position_code = 1 << 29;  // mid-scale of the ideal 30-bit ADC: 0.25 m
  CHECK(ok(s.sample(1, sample, c)));
  CHECK(c.fault == 0);
  // ACTIVE: apply and store are refused (gains and flash only in DISABLED).
  CHECK(ok(s.param_command(ParamOp::kApply, r, 5000)) && r.outcome == ParamOutcome::kNotDisabled);
  CHECK(ok(s.param_command(ParamOp::kStore, r, 5000)) && r.outcome == ParamOutcome::kNotDisabled);
  // Back to DISABLED: allowed again.
  CHECK(ok(s.control(supervisor::ControlWord::kRequestDisabled, st)));
  CHECK(ok(s.param_command(ParamOp::kApply, r, 5000)) && r.outcome == ParamOutcome::kOk);
  std::printf("QEMU: defaults at boot, range and design refusals, two stores (seq 1 slot 0, seq 2 "
              "slot 1), load back, apply in DISABLED, apply/store refused in ACTIVE, allowed again in DISABLED\n");
  return test::finish("test_params_qemu");
}
