// Issue 21: the clock security system's NMI path on the register model.
// The crystal stops while the loop runs ACTIVE (the IWDG started by the
// drive request): the hardware falls back to HSI and raises the NMI
// (RM0090 6.2.7), whose handler (stm32f4_clock.cc) clears CSSF, drives the
// valve off (PB0 low at the pin, DAC at 2048: PA4 at 1.650 V) and waits
// without refreshing anything. No tick runs after it; the IWDG resets the
// chip one timeout after the last refresh (at most 9.41 ms at 17 kHz).
// After that reset the fault history holds, in the order recorded, 0x40
// (watchdog reset: RCC_CSR.IWDGRSTF) and then 0x44 (backup clock: the
// crystal is still dead, the PLL runs from HSI). A crystal that recovers
// before the reset leaves 0x40 alone. With the IWDG never started
// (DISABLED, no drive request) the NMI starts it at its reset values
// (4 x 4096 / f_LSI: 0.512 s at 32 kHz) and the chip resets all the same.
#include <cstdio>

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/hal/stm32f4_clock.h"
#include "check.h"
#include "supervised_board.h"

using namespace aquaservo;
using W = supervisor::ControlWord;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {

constexpr std::uintptr_t kGpiobIdr = 0x40020410, kDacDor1 = 0x4000742C, kRccCir = 0x4002380C;

// Runs the loop (ACTIVE when drive), then stops the crystal; returns the
// time from the NMI to the watchdog's reset, seconds.
double crystal_fails(bool drive) {
  stm32model::Model& m = stm32model::fresh_model();
  m.hse_fails = false;
  m.nmi_handler = NMI_Handler;
  static hal::Stm32f4Backend board;
  board = hal::Stm32f4Backend{};
  board.init();
  CHECK((m.read(0x40023800, 4) & (1u << 19)) != 0);  // CSS on: the crystal runs
  loop::ControlLoop<hal::Stm32f4Backend> loop(board);
  stm32model::Supervised& sup = stm32model::g_supervised;
  sup.start(loop);
  stm32model::hold_position(m, board.position_scale());
  CHECK(loop.configure(core::ControllerConfig{}) == core::ConfigError::kOk);
  if (drive) {
    stm32model::start_and_request(m, board, sup.word, W::kRequestActive, 0.010);
    CHECK(board.valve_readback().valve_enabled);
  } else {
    CHECK(board.start_hardware_ticks());
    m.advance_s(0.010);
  }
  CHECK(sup.fault == supervisor::FaultCode::kNone);
  const std::uint64_t ticks_before = m.entries(hal::stm32f4::kPositionIrq);
  const double t_fail = m.now_s();
  m.fail_crystal();  // returns once the watchdog has reset the chip
  CHECK(m.nmi_taken);
  CHECK(m.watchdog_expired);
  CHECK(m.sysclk_hz() == 16000000u);                          // the hardware's fall-back to HSI
  CHECK((m.read(kRccCir, 4) & (1u << 7)) == 0);                // CSSF cleared by the handler
  CHECK((m.read(kGpiobIdr, 4) & 1u) == 0);                     // PB0 low at the pin
  CHECK(m.read(kDacDor1, 4) == 2048u);                         // the valve's closed centre
  CHECK(test::near(m.pa4_volts(), 3.3 * 2048 / 4095, 1e-9));   // 1.650 V on PA4
  CHECK(m.entries(hal::stm32f4::kPositionIrq) == ticks_before);  // no tick after the NMI
  return static_cast<double>(m.watchdog_expired_units) / stm32model::kUnitsPerSecond - t_fail;
}

// The boot after the watchdog's reset: the history, newest first.
std::vector<std::uint8_t> history_after_reset(bool crystal_back) {
  stm32model::Model& m = stm32model::model();
  m.reset('w');
  m.hse_fails = !crystal_back;
  static hal::Stm32f4Backend board;
  board = hal::Stm32f4Backend{};
  board.init();
  CHECK(m.sysclk_hz() == 128000000u);  // the PLL again, from HSE or HSI
  CHECK(board.on_backup_clock() == !crystal_back);
  app::FirmwareApp<hal::Stm32f4Backend> app(board);
  const supervisor::FaultHistory& h = app.loop().supervisor().history();
  std::vector<std::uint8_t> codes;
  for (std::size_t i = 0; i < h.size(); ++i) codes.push_back(static_cast<std::uint8_t>(h.at(i).code));
  return codes;
}

}  // namespace

int main() {
  if (!hal::stm32f4::clock::kFromHse) return test::finish("test_stm32f4_css (hsi build: no CSS)");
  for (const double lsi : {17000.0, 47000.0}) {
    stm32model::model().lsi_hz = lsi;
    const double to_reset_s = crystal_fails(true);
    const double timeout_s = 4.0 * 40 / lsi;
    std::printf("LSI %.0f Hz, ACTIVE: crystal stopped, valve off at once, reset %.3f ms later (timeout %.3f ms)\n",
                lsi, to_reset_s * 1e3, timeout_s * 1e3);
    CHECK(to_reset_s > 0.0 && to_reset_s <= timeout_s);
    const std::vector<std::uint8_t> h = history_after_reset(false);
    CHECK(h.size() == 2);
    if (h.size() == 2) {
      CHECK(h[1] == supervisor::kResetWatchdog);    // recorded first
      CHECK(h[0] == supervisor::kBootBackupClock);  // then the clock it came up on
    }
  }
  stm32model::model().lsi_hz = 32000.0;
  const double idle_s = crystal_fails(false);
  std::printf("LSI 32000 Hz, DISABLED (IWDG not started): reset %.3f s after the NMI (4 x 4096 / f_LSI = %.3f s)\n",
              idle_s, 4.0 * 4096 / 32000.0);
  CHECK(test::near(idle_s, 4.0 * 4096 / 32000.0, 4.0 / 32000.0));
  const std::vector<std::uint8_t> h = history_after_reset(true);
  CHECK(h.size() == 1 && h[0] == supervisor::kResetWatchdog);
  CHECK(stm32model::model().unmodelled_accesses == 0);
  return test::finish("test_stm32f4_css");
}
