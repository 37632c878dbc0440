// The reset out of FAULT_HOLD (supervisor.h): a fault whose reaction is
// HOLD (one overrun tick) takes the axis to FAULT_HOLD at the position
// captured at the fault; a fault-reset edge with HOLD requested returns it
// to HOLD only once the cause is gone, and keeps the captured position. A
// reset while the overrun persists is refused. Written to kill the
// mutation survivor that inverted "v.cause_mask == 0" on that transition
// (docs/mutation.md): no other test reset a FAULT_HOLD.
#include <cstdint>

#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/supervisor.h"
#include "check.h"

using namespace aquaservo::supervisor;

namespace {

TickInputs healthy(std::uint32_t tick, std::uint16_t cw, float y) {
  TickInputs in{};
  in.tick = tick;
  in.configured = true;
  in.control_word = cw;
  in.command_received = true;
  in.position_m = y;
  in.position_code = static_cast<std::int32_t>(tick);  // a live sensor: the code moves
  return in;
}

}  // namespace

int main() {
  constexpr std::uint32_t kPeriod = 1000000;  // timestamp units per period
  Supervisor s(default_config(), Platform{1e-6f, kPeriod});
  std::uint32_t k = 0;
  const std::uint16_t hold = ControlWord::kRequestHold;
  for (int i = 0; i < 3; ++i) s.step(healthy(k++, hold, 0.25f));
  CHECK(s.state() == DeviceState::kHold);
  // One overrun tick (compute beyond the period): HOLD reaction.
  TickInputs over = healthy(k++, hold, 0.2502f);
  over.compute_stamps = 2 * kPeriod;
  CHECK(s.step(over).fault_taken == FaultCode::kOverrun);
  CHECK(s.state() == DeviceState::kFaultReaction);
  TickOutputs o = s.step(healthy(k++, hold, 0.2502f));
  CHECK(o.state == DeviceState::kFaultHold && o.drive && o.setpoint_m == 0.2502f);
  // A reset edge while the overrun persists: refused, FAULT_HOLD kept.
  TickInputs again = healthy(k++, hold | ControlWord::kFaultReset, 0.2502f);
  again.compute_stamps = 2 * kPeriod;
  o = s.step(again);
  CHECK(o.state == DeviceState::kFaultHold);
  s.step(healthy(k++, hold, 0.2502f));  // the reset bit falls, the cause is gone
  CHECK(s.state() == DeviceState::kFaultHold);
  // A reset edge with the cause gone: HOLD, on the position captured at the fault.
  o = s.step(healthy(k++, hold | ControlWord::kFaultReset, 0.2502f));
  CHECK(o.state == DeviceState::kHold && o.drive && o.setpoint_m == 0.2502f);
  return aquaservo::test::finish("test_fault_hold_reset");
}
