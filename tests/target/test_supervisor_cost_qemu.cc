// Cost of the supervisor (state machine + monitors) per tick on the
// Cortex-M4F instruction set: the QEMU image under -icount shift=0 (one
// instruction per virtual ns, so one count of its 25 MHz timestamp is 40
// instructions) reports each tick's compute time. The mean over N
// supervised ticks (kTick, ACTIVE, at rest on the setpoint) minus the mean
// over N unsupervised ticks (kSample, same samples) is what supervising
// costs: the supervisor step, its inputs and the output decision (157
// instructions, of which Supervisor::step's quiet path is 59; the issue's
// budget of 60 for the supervisor alone is checked by test_supervisor_cost,
// tests/target/supervisor_cost.sh).
//
// usage: test_supervisor_cost_qemu IMAGE.elf
#include <cstdio>
#include <string>

#include "aquaservo/plant_sim/pil_run.h"
#include "check.h"

using namespace aquaservo;

namespace {

constexpr int kTicks = 300;

bool open(plant_sim::PilTarget& t, const char* elf) {
  plant_sim::PilLink link;
  link.path = elf;
  std::string err;
  if (!t.open(link, true, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return false;
  }
  const protocol::MonitorWire watch{supervisor::Monitor::kLinkTimeout, true,
                                    supervisor::Reaction::kDisable, 0.0f, 10000};
  return t.session().link_mode() && t.session().monitor_set(watch) &&
         t.session().configure(core::ControllerConfig{});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: test_supervisor_cost_qemu IMAGE.elf\n");
    return 2;
  }
  const std::int32_t code = 601295421;  // 0.28 m on the ideal ADC: at rest on the setpoint
  double supervised = 0.0, unsupervised = 0.0;
  {
    plant_sim::PilTarget t;
    if (!open(t, argv[1])) return 1;
    protocol::TickReply r{};
    for (std::uint32_t k = 0; k < 3; ++k)
      CHECK(t.session().tick({k, {code, 0, 0, true}, supervisor::ControlWord::kRequestActive, true, true, 0.28f}, r));
    CHECK((r.status_word & 0xF) == 0b1111 && r.valve_enabled);
    std::uint64_t sum = 0;
    for (std::uint32_t k = 0; k < kTicks; ++k) {
      CHECK(t.session().tick({3 + k, {code, 0, 0, true}, supervisor::ControlWord::kRequestActive, true, false, 0.28f}, r));
      sum += r.compute;
    }
    CHECK((r.status_word & 0xF) == 0b1111 && r.fault_taken == supervisor::FaultCode::kNone);
    supervised = static_cast<double>(sum) / kTicks;
  }
  {
    plant_sim::PilTarget t;
    if (!open(t, argv[1])) return 1;
    protocol::DeviceStatus st{};
    CHECK(t.session().control(supervisor::ControlWord::kRequestActive, st));
    protocol::CommandReply c{};
    std::uint64_t sum = 0;
    for (std::uint32_t k = 0; k < kTicks + 3; ++k) {
      CHECK(t.session().sample(k, {code, 0, 0, true}, c));
      if (k >= 3) sum += c.compute;
    }
    CHECK(c.fault == 0);
    unsupervised = static_cast<double>(sum) / kTicks;
  }
  const double per_count = 40.0;  // instructions per 25 MHz count under -icount shift=0
  std::printf("tick compute: supervised %.2f counts, unsupervised %.2f counts; supervisor adds %.0f instructions per tick\n",
              supervised, unsupervised, (supervised - unsupervised) * per_count);
  CHECK(supervised > unsupervised);  // the supervisor is not free: the measurement sees it
  return test::finish("test_supervisor_cost_qemu");
}
