// The QEMU image's link monitor: after the host stops sending, the valve
// no longer stays enabled at its last code. The image runs under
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

using namespace aquaservo;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: test_link_monitor_qemu IMAGE.elf\n");
    return 2;
  }
  plant_sim::PilLink link;
  link.path = argv[1];
  plant_sim::PilTarget target;
  std::string err;
  if (!target.open(link, true, err)) {
    std::fprintf(stderr, "test_link_monitor_qemu: %s\n", err.c_str());
    return 1;
  }
  plant_sim::PilSession& s = target.session();
  const hal::AdcScale adc = target.hello().adc;
  const hal::DacScale dac = target.hello().dac;
  const protocol::MonitorConfig watch{protocol::MonitorId::kLink, protocol::Reaction::kDisable,
                                      0.0f, 20};
  protocol::DeviceStatus st{};
  CHECK(s.link_mode() && s.configure(core::ControllerConfig{}) && s.monitor_set(watch));
  protocol::MonitorConfig back{};
  CHECK(s.monitor_get(protocol::MonitorId::kLink, back) && back.debounce_ticks == 20);
  CHECK(s.control({protocol::Request::kActive, false}, st));
  CHECK((st.status_word & 0xF) == static_cast<std::uint16_t>(protocol::DeviceState::kActive));

  // 5 mm short of the setpoint: the first tick drives the valve at +10 V,
  // the next ones still forward (the estimated velocity takes some back).
  const std::int32_t code = static_cast<std::int32_t>(0.275 / adc.metres_per_count);
  protocol::CommandReply c{};
  CHECK(s.sample(0, {code, 0.0f, 0.0f, true}, c));
  CHECK(c.valve_code == dac.max_code);
  for (std::uint32_t k = 1; k < 3; ++k) CHECK(s.sample(k, {code, 0.0f, 0.0f, true}, c));
  CHECK(c.valve_code > dac.zero_code);

  // The host goes silent (reads only). The image must drop the valve.
  protocol::ObserveReply o{};
  int reads = 0;
  for (; reads < 2000; ++reads) {
    CHECK(s.observe(o));
    if (!o.valve_enabled) break;
  }
  std::printf("link monitor: valve dropped after %d read-backs; code %d\n", reads, o.valve_code);
  CHECK(!o.valve_enabled && o.valve_code == dac.zero_code);
  CHECK(s.heartbeat(st));
  CHECK((st.status_word & 0xF) == static_cast<std::uint16_t>(protocol::DeviceState::kFaultDisabled));
  CHECK((st.status_word & protocol::status_bits::kLinkTimeout) != 0);
  CHECK(st.tick == 3);  // no tick ran while the host was silent: the main loop reacted
  // Until the master resets with its request lowered, it stays off.
  CHECK(!s.control({protocol::Request::kActive, false}, st));
  CHECK(s.control({protocol::Request::kDisabled, true}, st));
  CHECK((st.status_word & 0xF) == static_cast<std::uint16_t>(protocol::DeviceState::kDisabled));
  return test::finish("test_link_monitor_qemu");
}
