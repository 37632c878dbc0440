// Bare-metal count of the instructions one Supervisor::step takes on the
// Cortex-M4F (a fault-free ACTIVE tick: setpoint received, noisy code,
// observer innovation valid), between two marker calls.
// tests/target/supervisor_cost.sh builds it and counts under QEMU.
#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/supervisor.h"
using namespace aquaservo::supervisor;
extern "C" [[gnu::noinline, gnu::used]] void mark_begin() { asm volatile(""); }
extern "C" [[gnu::noinline, gnu::used]] void mark_end() { asm volatile(""); }
[[gnu::noinline]] TickOutputs sup_step(Supervisor& s, const TickInputs& in) { return s.step(in); }
volatile std::uint16_t g_sink;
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
  in.position_m = 0.28f;
  for (std::uint32_t k = 0; k < 10; ++k) { in.tick = k; in.position_code = 601295421 + (k & 3); g_sink = sup_step(sup, in).status_word; }
  for (std::uint32_t k = 10; k < 110; ++k) {
    in.tick = k;
    in.position_code = 601295421 + (k * 7 & 15);
    in.position_m = 0.28f + 1e-6f * static_cast<float>(k & 3);
    in.innovation_m = 2e-6f * static_cast<float>(static_cast<int>(k % 5) - 2);
    in.velocity_est_mps = 1e-4f;
    in.setpoint_received = true;
    in.setpoint_m = 0.28f;
    if (k == 100) mark_begin();
    g_sink = sup_step(sup, in).status_word;
    if (k == 100) mark_end();
  }
  for (;;) {}
}
