// The stroke monitor takes the parameter set's stroke and soft limits
// (issue 16, "The stroke monitor ignores the parameter set"). The issue's
// axis: stroke.max_m = 0.283, limits.soft_max_m = 0.2805. Its set reaches
// the supervisor through params::apply -> loop::Axis -> loop::apply_stroke
// (the path ControlLoop::configure(cfg, gains, axis) takes); a position
// past 0.2805 m raises the limit-touched bit and trips the stroke fault at
// once (tolerance 0, debounce 1), 2.5 mm before the end stop. The tolerance
// rule (at most half the way from a soft limit to its end stop) is checked
// at its edge on both sides. The compiled-in axis keeps default_config()'s
// 0.002 / 0.498 m bit for bit.
#include <cstdio>

#include "aquaservo/loop/axis.h"
#include "aquaservo/params/axis.h"
#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/supervisor.h"
#include "check.h"

using namespace aquaservo;
using supervisor::SupervisorConfigError;

namespace {

supervisor::TickInputs healthy(std::uint32_t tick, float y_m) {
  supervisor::TickInputs in{};
  in.tick = tick;
  in.configured = true;
  in.control_word = supervisor::ControlWord::kRequestActive;
  in.command_received = true;
  in.position_m = y_m;
  in.position_code = static_cast<std::int32_t>(tick);  // a live sensor: the code moves
  in.innovation_valid = true;
  return in;
}

float& stroke_tolerance(supervisor::SupervisorConfig& c) {
  return c.monitors[static_cast<std::size_t>(supervisor::Monitor::kStrokeLimit)].threshold;
}

}  // namespace

int main() {
  // The compiled-in axis: exactly the defaults.
  const supervisor::SupervisorConfig d = supervisor::default_config();
  const supervisor::SupervisorConfig same = loop::with_stroke(d, loop::Axis{});
  CHECK(same.soft_min_m == 0.002f && same.soft_max_m == 0.498f);
  CHECK(same.stroke_min_m == 0.0f && same.stroke_max_m == 0.5f);

  // The set, through the shared apply path.
  params::ParamSet p{};
  p.stroke_max_m = 0.283;
  p.soft_max_m = 0.2805;
  const params::Applied a = params::apply(p);
  CHECK(a.check.ok());
  CHECK(a.axis.stroke_min_m == 0.0f && a.axis.stroke_max_m == 0.283f);
  supervisor::SupervisorConfig c = loop::with_stroke(d, a.axis);
  CHECK(c.stroke_max_m == 0.283f && c.soft_max_m == 0.2805f);  // 2.5 mm inside the end stop: kept
  CHECK(c.soft_min_m == 0.002f);  // the set's 0 pulled 2 mm inside the retracted end stop
  CHECK(supervisor::validate(c).error == SupervisorConfigError::kOk);

  // Validation against the set's end stops, not [0, 0.5].
  supervisor::SupervisorConfig bad = c;
  bad.soft_max_m = 0.29f;  // beyond the 0.283 m end stop (inside the old 0.5 m)
  CHECK(supervisor::validate(bad).error == SupervisorConfigError::kSoftLimits);
  bad = c;
  bad.stroke_min_m = -2.5f;  // beyond the field table's -2 m
  CHECK(supervisor::validate(bad).error == SupervisorConfigError::kSoftLimits);
  // Tolerance: room above is 0.283 - 0.2805 = 2.5 mm, half of it 1.25 mm
  // (soft_min 10 mm up, so the upper side decides).
  bad = c;
  bad.soft_min_m = 0.01f;
  stroke_tolerance(bad) = 0.0012f;
  CHECK(supervisor::validate(bad).error == SupervisorConfigError::kOk);
  stroke_tolerance(bad) = 0.0013f;
  CHECK(supervisor::validate(bad).error == SupervisorConfigError::kThreshold &&
        supervisor::validate(bad).monitor == supervisor::Monitor::kStrokeLimit);
  // Room below is 2 mm (0.002 - 0): 1 mm is the edge there.
  bad = c;
  stroke_tolerance(bad) = 0.001f;
  CHECK(supervisor::validate(bad).error == SupervisorConfigError::kOk);
  stroke_tolerance(bad) = 0.0011f;
  CHECK(supervisor::validate(bad).error == SupervisorConfigError::kThreshold);
  // The old 0.05 m tolerance on the compiled-in axis would trip 48 mm past the end stop.
  bad = d;
  stroke_tolerance(bad) = 0.05f;
  CHECK(supervisor::validate(bad).error == SupervisorConfigError::kThreshold);
  // The 1 m lift axis of docs/cylinders: soft limits 0.02 / 0.98 m as set.
  loop::Axis la{};
  la.stroke_max_m = 1.0f;
  la.setpoint_min_m = 0.02f;
  la.setpoint_max_m = 0.98f;
  const supervisor::SupervisorConfig lc = loop::with_stroke(d, la);
  CHECK(lc.soft_min_m == 0.02f && lc.soft_max_m == 0.98f && lc.stroke_max_m == 1.0f);
  CHECK(supervisor::validate(lc).error == SupervisorConfigError::kOk);
  // An 8 mm tolerance fits the lift (room 20 mm); moved to the issue's
  // axis, apply_stroke() cuts it to the 1 mm that axis leaves room for.
  supervisor::SupervisorConfig wide = lc;
  stroke_tolerance(wide) = 0.008f;
  CHECK(supervisor::validate(wide).error == SupervisorConfigError::kOk);
  supervisor::SupervisorConfig cut = loop::with_stroke(wide, a.axis);
  CHECK(stroke_tolerance(cut) == 0.001f && supervisor::validate(cut).error == SupervisorConfigError::kOk);

  // The monitor on the axis: ACTIVE at 0.28 m, then past 0.2805 m.
  supervisor::Supervisor s(c, supervisor::Platform{1e-6f, 1000000});
  std::uint32_t k = 0;
  supervisor::TickOutputs out{};
  for (int i = 0; i < 4; ++i) out = s.step(healthy(k++, 0.28f));
  CHECK(out.state == supervisor::DeviceState::kActive);
  CHECK((out.status_word & supervisor::StatusWord::kLimitTouched) == 0);
  out = s.step(healthy(k++, 0.2805f));  // at the soft limit: touched, not beyond
  CHECK((out.status_word & supervisor::StatusWord::kLimitTouched) != 0);
  CHECK(out.fault_taken == supervisor::FaultCode::kNone);
  out = s.step(healthy(k++, 0.28077f));  // where the run sat with no fault
  CHECK((out.status_word & supervisor::StatusWord::kLimitTouched) != 0);
  CHECK(out.fault_taken == supervisor::FaultCode::kStrokeLimit);
  CHECK(out.state == supervisor::DeviceState::kFaultDisabled || out.state == supervisor::DeviceState::kFaultReaction);
  CHECK(!out.drive);

  // The same position under the compiled-in limits would not trip: the
  // set's limits, not 0.498 m, decide.
  supervisor::Supervisor old(d, supervisor::Platform{1e-6f, 1000000});
  k = 0;
  for (int i = 0; i < 4; ++i) out = old.step(healthy(k++, 0.28f));
  out = old.step(healthy(k++, 0.28077f));
  CHECK(out.fault_taken == supervisor::FaultCode::kNone && out.state == supervisor::DeviceState::kActive);
  return test::finish("test_supervisor_stroke");
}
