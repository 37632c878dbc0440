// FAULT_HOLD stays supervised (issue 16). The supervisor alone, fed the
// nominal plant's exact discrete response to its own commands: an overrun
// (reaction HOLD) during a 5 V move holds the position captured at the
// fault's tick (not the move's start, not its target); a sensor that then
// freezes while the valve still commands motion escalates FAULT_HOLD to
// FAULT_DISABLED (valve off) within the frozen-travel threshold's ticks;
// and the supervision observer's residual catches a 0.5 mm jump in the
// reading while holding. Each check fails when its monitor is broken.
#include <cstdio>

#include "aquaservo/core/controller.h"
#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/supervisor.h"
#include "check.h"

using namespace aquaservo;
using supervisor::DeviceState;
using supervisor::FaultCode;

namespace {

constexpr float kLsbM = 1.0e-7f;

// The nominal plant, exact ZOH: x = [position, velocity, acceleration].
struct Plant {
  double x[3] = {0.25, 0.0, 0.0};
  void hold(double u_v) {
    const auto& d = core::kDesign;
    double n[3];
    for (int i = 0; i < 3; ++i) n[i] = d.phi(i, 0) * x[0] + d.phi(i, 1) * x[1] + d.phi(i, 2) * x[2] + d.gamma(i, 0) * u_v;
    for (int i = 0; i < 3; ++i) x[i] = n[i];
  }
};

struct Rig {
  supervisor::Supervisor sup{supervisor::default_config(), {kLsbM, 25000}};
  Plant plant;
  std::uint32_t tick = 0;
  bool frozen = false;
  std::int32_t code = 0;
  double offset_m = 0.0;
  Rig() {
    const core::StepGains<float> g = core::make_step_gains<float>(core::ControllerConfig{});
    sup.set_model(supervisor::plant_model(g, 0.0));
  }
  // One tick: the sample of the plant now, the command of the previous tick.
  supervisor::TickOutputs step(float u_prev_v, std::uint32_t compute_stamps = 100) {
    supervisor::TickInputs in{};
    in.tick = tick++;
    in.configured = true;
    in.control_word = supervisor::ControlWord::kRequestActive;
    in.command_received = true;
    in.setpoint_received = true;
    in.setpoint_m = 0.4f;
    if (!frozen) code = static_cast<std::int32_t>((plant.x[0] + offset_m) / kLsbM + 0.5);
    in.position_code = code;
    in.position_m = static_cast<float>(code) * kLsbM;
    in.valve_v = u_prev_v;
    in.compute_stamps = compute_stamps;
    return sup.step(in);
  }
};

}  // namespace

int main() {
  {  // Overrun mid-move: HOLD at the fault's position, then a frozen sensor escalates.
    Rig r;
    float u = 0.0f;
    for (int k = 0; k < 5; ++k) r.step(u);  // INIT -> DISABLED -> HOLD -> ACTIVE
    CHECK(r.sup.state() == DeviceState::kActive);
    u = 5.0f;  // a move toward 0.4 m at 5 V (50 mm/s)
    for (int k = 0; k < 60; ++k) {
      r.plant.hold(u);
      CHECK(r.step(u).fault_taken == FaultCode::kNone);
    }
    r.plant.hold(u);
    const supervisor::TickOutputs o = r.step(u, 30000);  // compute 1.2 periods: overrun
    CHECK(o.fault_taken == FaultCode::kOverrun);
    const float captured_m = static_cast<float>(r.code) * kLsbM;
    std::printf("overrun at %.6f m: hold setpoint %.6f m\n", captured_m, o.setpoint_m);
    CHECK(o.setpoint_m == captured_m);  // the position at the fault, not 0.25 or 0.4
    CHECK(captured_m > 0.251f);
    // The loop holds: a P-like command toward the hold setpoint, which the
    // plant follows; then the sensor freezes while the command still moves.
    r.plant.hold(u);
    CHECK(r.step(u).state == DeviceState::kFaultHold);
    CHECK(r.sup.config().monitors[static_cast<std::size_t>(supervisor::Monitor::kOverrun)].reaction ==
          supervisor::Reaction::kHold);
    r.frozen = true;
    int escalated = -1;
    for (int k = 0; k < 40 && escalated < 0; ++k) {
      r.plant.hold(u);
      const supervisor::TickOutputs h = r.step(u);
      if (h.fault_taken == FaultCode::kSensorFrozen) escalated = k;
      else CHECK(h.state == DeviceState::kFaultHold && h.setpoint_m == captured_m);
    }
    r.plant.hold(0.0);
    const supervisor::TickOutputs end = r.step(0.0f);
    std::printf("frozen sensor in FAULT_HOLD: sensor-frozen after %d ticks, state %d, drive %d\n", escalated,
                static_cast<int>(end.state), end.drive);
    // 5 V moves the model 50 um a tick: 0.4 mm of travel in 8-9 ticks.
    CHECK(escalated >= 6 && escalated <= 12);
    CHECK(end.state == DeviceState::kFaultDisabled && !end.drive);
  }
  {  // A 0.5 mm jump of the reading at rest in ACTIVE: the residual, that tick.
    Rig r;
    for (int k = 0; k < 40; ++k) r.step(0.0f);
    r.offset_m = 0.0005;
    const supervisor::TickOutputs o = r.step(0.0f);
    CHECK(o.fault_taken == FaultCode::kInnovation);
    // The floor: 6 sigma of the 10 um declared noise plus the 25 um model
    // floor, 85 um: a 50 um jump is noise, a 100 um one is not.
    Rig q;
    for (int k = 0; k < 40; ++k) q.step(0.0f);
    q.offset_m = 0.00005;
    CHECK(q.step(0.0f).fault_taken == FaultCode::kNone);
    q.offset_m = 0.0001;
    CHECK(q.step(0.0f).fault_taken == FaultCode::kInnovation);
  }
  return test::finish("test_supervisor_hold");
}
