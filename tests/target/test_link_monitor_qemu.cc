// The QEMU image's link watch: after the host stops sending, the valve no
// longer stays enabled at its last code, and it stays off until the master
// resets. The image runs under
// -icount shift=0, so its 25 MHz timestamp advances with the instructions
// its main loop spins through while the host is silent; the host only
// reads the outputs back (observe requests are not commands, so they do
// not count as the master being alive).
//
// usage: test_link_monitor_qemu IMAGE.elf
#include <cstdio>
#include <string>

#include "aquaservo/plant_sim/pil_run.h"
#include "check.h"
#include "qemu_target.h"

using namespace aquaservo;

int main(int argc, char** argv) {
  plant_sim::PilTarget target;
  if (const int rc = test::open_qemu_target(argc, argv, "test_link_monitor_qemu", true, target)) return rc;
  plant_sim::PilSession& s = target.session();
  const hal::AdcScale adc = target.hello().adc;
  const hal::DacScale dac = target.hello().dac;
  using supervisor::DeviceState;
  using supervisor::ControlWord;
  const auto state = [](std::uint16_t w) {
    return static_cast<DeviceState>(w & supervisor::StatusWord::kStateMask);
  };
  // A short watch (5 ticks): while the host is silent the image's virtual
  // clock advances only by the instructions it spins through between the
  // read-backs, and how many it spins per read-back depends on the host's
  // scheduling (about 110 to 9000 measured), so a long watch needs an
  // unbounded number of read-backs on a fast, idle host.
  const protocol::MonitorWire watch{supervisor::Monitor::kLinkTimeout, true,
                                    supervisor::Reaction::kHold, 0.0f, 5};
  CHECK(s.link_mode() && s.configure(core::ControllerConfig{}) && s.monitor_set(watch));
  protocol::MonitorWire back{};
  CHECK(s.monitor_get(supervisor::Monitor::kLinkTimeout, back) && back.debounce_ticks == 5);

  // Supervised ticks: DISABLED, HOLD, ACTIVE, then 5 mm short of the
  // setpoint the valve is driven forward.
  const std::int32_t code = static_cast<std::int32_t>(0.275 / adc.metres_per_count);
  protocol::TickReply t{};
  for (std::uint32_t k = 0; k < 4; ++k)
    CHECK(s.tick({k, {code, 0.0f, 0.0f, true}, ControlWord::kRequestActive, true, true, 0.28f}, t));
  CHECK(state(t.status_word) == DeviceState::kActive && t.valve_enabled);
  CHECK(t.valve_code > dac.zero_code);

  // The host goes silent (reads only: observe is not a command). The image
  // must drop the valve without a tick from the host.
  protocol::ObserveReply o{};
  int reads = 0;
  for (; reads < 20000; ++reads) {
    CHECK(s.observe(o));
    if (!o.valve_enabled) break;
  }
  std::printf("link monitor: valve dropped after %d read-backs; code %d\n", reads, o.valve_code);
  CHECK(!o.valve_enabled && o.valve_code == dac.zero_code);
  protocol::DeviceStatus st{};
  CHECK(s.heartbeat(st));
  CHECK(state(st.status_word) == DeviceState::kDisabled);
  CHECK((st.status_word & protocol::kStatusLinkLost) != 0);
  CHECK(st.tick == 5);  // the host's four and the one that lowered the request
  // A master that comes back asking for ACTIVE stays off until it resets
  // with its request lowered.
  for (std::uint32_t k = 10; k < 14; ++k)
    CHECK(s.tick({k, {code, 0.0f, 0.0f, true}, ControlWord::kRequestActive, true, true, 0.28f}, t));
  CHECK(!t.valve_enabled && state(t.status_word) == DeviceState::kDisabled);
  CHECK(s.tick({14, {code, 0.0f, 0.0f, true}, ControlWord::kRequestDisabled | ControlWord::kFaultReset,
                true, false, 0.28f}, t));
  CHECK((t.status_word & protocol::kStatusLinkLost) == 0);
  CHECK(s.tick({15, {code, 0.0f, 0.0f, true}, ControlWord::kRequestActive, true, true, 0.28f}, t));
  CHECK(t.valve_enabled && state(t.status_word) == DeviceState::kHold);
  return test::finish("test_link_monitor_qemu");
}
