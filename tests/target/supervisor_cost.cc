// Bare-metal count of the instructions one Supervisor::step takes on the
// Cortex-M4F, between two marker calls, for four kinds of tick:
//   1 quiet ACTIVE tick at rest (setpoint repeated as heartbeat, noisy code,
//     observer innovation valid): the fast path;
//   2 the same with the DISABLED state (valve not driven);
//   3 an ACTIVE tick during a step move (the tube reference moving): the
//     full evaluation;
//   4 a tick taking a fault (open wire): the slowest path;
//   5 an empty call of the same shape, the baseline subtracted from 1-4.
// tests/target/supervisor_cost.sh builds it and counts under QEMU; the
// image ends itself with a semihosting exit after the last marker.
#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/supervisor.h"
using namespace aquaservo::supervisor;
extern "C" [[gnu::noinline, gnu::used]] void mark_begin() { asm volatile(""); }
extern "C" [[gnu::noinline, gnu::used]] void mark_end() { asm volatile(""); }
[[gnu::noinline]] std::uint16_t sup_step(Supervisor& s, const TickInputs& in) { return s.step(in).status_word; }
// The baseline: the same call and result, no work (aquabench's method).
[[gnu::noinline]] std::uint16_t sup_empty(Supervisor& s, const TickInputs&) { return s.state() == DeviceState::kInit ? 0 : 1; }
volatile std::uint16_t g_sink;

namespace {

// A live sensor at y with the code moving, innovation valid and small.
void live(TickInputs& in, std::uint32_t k, float y) {
  in.tick = k;
  in.position_code = 601295421 + static_cast<std::int32_t>(k * 7 & 15);
  in.position_m = y + 1e-6f * static_cast<float>(k & 3);
  in.innovation_m = 2e-6f * static_cast<float>(static_cast<int>(k % 5) - 2);
  in.velocity_est_mps = 1e-4f;
  in.setpoint_received = true;
}

void measured(Supervisor& s, const TickInputs& in) {
  mark_begin();
  g_sink = sup_step(s, in);
  mark_end();
}

void baseline(Supervisor& s, const TickInputs& in) {
  mark_begin();
  g_sink = sup_empty(s, in);
  mark_end();
}

[[noreturn]] void exit_qemu() {
  // SYS_EXIT (0x18) with ADP_Stopped_ApplicationExit (0x20026).
  asm volatile("movs r0, #0x18\n ldr r1, =0x20026\n bkpt 0xab" ::: "r0", "r1", "memory");
  for (;;) {}
}

}  // namespace

int main() {
  SupervisorConfig c = default_config();
  c.sensor_noise_m = 2e-6f;
  c.innovation_sigma_m = 1.55e-5f;
  static Supervisor sup(c, Platform{4.656613e-10f, 25000});
  TickInputs in{};
  in.configured = true;
  in.control_word = ControlWord::kRequestActive;
  in.command_received = true;
  in.innovation_valid = true;
  in.setpoint_m = 0.28f;
  std::uint32_t k = 0;
  for (; k < 100; ++k) { live(in, k, 0.28f); g_sink = sup_step(sup, in); }
  live(in, k++, 0.28f);
  measured(sup, in);  // 1: quiet ACTIVE
  // 2: DISABLED, quiet.
  in.control_word = ControlWord::kRequestDisabled;
  for (std::uint32_t i = 0; i < 10; ++i, ++k) { live(in, k, 0.28f); g_sink = sup_step(sup, in); }
  live(in, k++, 0.28f);
  measured(sup, in);
  // 3: ACTIVE, a 20 mm step under way (the tube moves toward r).
  in.control_word = ControlWord::kRequestActive;
  for (std::uint32_t i = 0; i < 10; ++i, ++k) { live(in, k, 0.28f); g_sink = sup_step(sup, in); }
  in.setpoint_m = 0.30f;
  for (std::uint32_t i = 0; i < 10; ++i, ++k) { live(in, k, 0.28f + 1e-4f * static_cast<float>(i)); g_sink = sup_step(sup, in); }
  live(in, k++, 0.281f);
  measured(sup, in);
  // 4: open wire.
  live(in, k++, 0.281f);
  in.position_input = PositionInput::kRange;
  in.position_code = -5;
  measured(sup, in);
  baseline(sup, in);  // 5: the empty call
  exit_qemu();
}
