// The board's clock on the register model: after init() the RCC registers
// give SYSCLK = HCLK 128 MHz, APB1 = APB2 = 32 MHz, the APB1 timers 64 MHz,
// with the flash wait states set before the switch; the rates the
// peripherals then run at are the nominal ones within 0.1 %: the tick
// period 1 ms (measured in model time), 115200 Bd (PCLK1 / BRR).
// Without a crystal the hse build runs the PLL from HSI at the same rates
// and records the backup clock in the fault history.
#include <cstdio>

#include "aquaservo/app/firmware_app.h"
#include "check.h"
#include "model_board.h"

using namespace aquaservo;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {

std::uint64_t g_ticks = 0;

void clock_tree(bool crystal) {
  stm32model::Model& m = stm32model::fresh_model();
  m.hse_fails = !crystal;
  static hal::Stm32f4Backend board;
  board = hal::Stm32f4Backend{};
  board.init();
  CHECK(m.sysclk_hz() == 128000000u && m.hclk_hz() == 128000000u);
  CHECK(m.pclk1_hz() == 32000000u && m.pclk2_hz() == 32000000u && m.tim2_clk_hz() == 64000000u);
  CHECK(m.clock_errors == 0);
  CHECK(board.on_backup_clock() == (hal::stm32f4::clock::kFromHse && !crystal));
  const bool css = (m.read(0x40023800, 4) & (1u << 19)) != 0;
  CHECK(css == (hal::stm32f4::clock::kFromHse && crystal));  // CSS watches a running crystal only

  // Tick period: 1000 ticks take 1.000 s.
  stm32model::g_on_tick = [] { ++g_ticks; };
  g_ticks = 0;
  CHECK(board.start_hardware_ticks());
  CHECK(stm32model::run_one_tick(m));
  const double t0 = m.now_s();
  const std::uint64_t n0 = g_ticks;
  while (g_ticks < n0 + 1000) m.advance_s(10e-6);
  const double period_s = (m.now_s() - t0) / 1000.0;
  // The baud rate the USART makes of PCLK1 and the BRR it was given.
  const double baud = static_cast<double>(m.pclk1_hz()) / m.read(0x40004408, 4);
  std::printf("%s: SYSCLK %u Hz, tick period %.6f ms (%+.4f %%), USART2 %.1f Bd (%+.4f %%)\n",
              crystal ? "crystal" : "no crystal", m.sysclk_hz(), period_s * 1e3, (period_s / 1e-3 - 1) * 100,
              baud, (baud / 115200 - 1) * 100);
  CHECK(test::near(period_s, 1e-3, 1e-6));
  CHECK(test::near(baud, 115200.0, 115.2));

  hal::Stm32f4Backend copy = board;  // the app records the boot state
  app::FirmwareApp<hal::Stm32f4Backend> app(copy);
  const supervisor::FaultHistory& h = app.loop().supervisor().history();
  const bool backup = hal::stm32f4::clock::kFromHse && !crystal;
  CHECK(h.size() == (backup ? 2u : 1u));
  if (backup) CHECK(static_cast<std::uint8_t>(h.at(0).code) == supervisor::kBootBackupClock);
  CHECK(m.unmodelled_accesses == 0);
}

}  // namespace

int main() {
  clock_tree(true);
  clock_tree(false);
  return test::finish("test_stm32f4_clock");
}
