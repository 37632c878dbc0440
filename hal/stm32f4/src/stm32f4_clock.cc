// Clock set-up of the STM32F407 board (RM0090 6.3): the PLL of
// stm32f4_clock_tree.h from the HSE crystal (or the HSI RC in the hsi
// build), flash wait states before the switch, bus prescalers, the clock
// security system. Runs first in init(), on the reset clock (HSI 16 MHz).
#include "aquaservo/hal/stm32f4_clock.h"

#include "aquaservo/hal/stm32f4_clock_tree.h"
#include "aquaservo/hal/stm32f4_core.h"

namespace aquaservo::hal::stm32f4 {
namespace {

using mmio::reg;
namespace ct = clock;

constexpr std::uintptr_t kRcc = 0x40023800;
constexpr std::uintptr_t kRccCr = kRcc + 0x00, kRccPllcfgr = kRcc + 0x04, kRccCfgr = kRcc + 0x08,
                         kRccCir = kRcc + 0x0C;
constexpr std::uint32_t kHseOn = 1u << 16, kHseRdy = 1u << 17, kCssOn = 1u << 19, kPllOn = 1u << 24,
                        kPllRdy = 1u << 25;
constexpr std::uint32_t kCssc = 1u << 23;
constexpr std::uintptr_t kFlashAcr = 0x40023C00;
constexpr std::uint32_t kPrften = 1u << 8, kIcen = 1u << 9, kDcen = 1u << 10;
constexpr std::uint32_t kSwPll = 2, kSwsShift = 2;
// PPRE field: 0xx = /1, 100 = /2, 101 = /4, 110 = /8, 111 = /16.
constexpr std::uint32_t ppre(std::uint32_t div) { return div == 1 ? 0 : div == 2 ? 4 : div == 4 ? 5 : div == 8 ? 6 : 7; }
constexpr std::uint32_t kCfgr = (ppre(ct::kApb1Div) << 10) | (ppre(ct::kApb2Div) << 13);  // HPRE /1

// HSE start-up is at most 2 ms (DS8626); a poll costs >= 4 cycles of the
// 16 MHz HSI, so 20000 polls wait >= 5 ms. The PLL locks in < 0.2 ms.
constexpr int kReadyPolls = 20000;

bool wait_set(std::uintptr_t r, std::uint32_t mask, std::uint32_t value) {
  for (int i = 0; i < kReadyPolls; ++i)
    if ((reg(r) & mask) == value) return true;
  return false;
}

}  // namespace

ClockSetup clock_init() {
  ClockSetup out{};
  bool hse = false;
  if (ct::kFromHse) {
    reg(kRccCr) |= kHseOn;
    hse = wait_set(kRccCr, kHseRdy, kHseRdy);
    if (!hse) reg(kRccCr) &= ~kHseOn;  // no crystal: the PLL from HSI, same rates
  }
  // The PLL input is 2 MHz either way: HSE / 4 or HSI / 8.
  const std::uint32_t m = hse ? ct::kHseHz / ct::kVcoInHz : ct::kHsiHz / ct::kVcoInHz;
  reg(kRccPllcfgr) = m | (ct::kPllN << 6) | ((ct::kPllP / 2 - 1) << 16) | ((hse ? 1u : 0u) << 22) |
                     (ct::kPllQ << 24);
  reg(kRccCr) |= kPllOn;
  if (!wait_set(kRccCr, kPllRdy, kPllRdy)) return out;  // still on HSI 16 MHz: not usable
  // Wait states before the faster clock (RM0090 3.5.1), read back.
  reg(kFlashAcr) = ct::kFlashLatency | kPrften | kIcen | kDcen;
  if (!wait_set(kFlashAcr, 0xF, ct::kFlashLatency)) return out;
  reg(kRccCfgr) = kCfgr | kSwPll;
  if (!wait_set(kRccCfgr, 3u << kSwsShift, kSwPll << kSwsShift)) return out;
  if (hse) reg(kRccCr) |= kCssOn;  // an HSE failure now raises the NMI
  out.running = true;
  out.backup_clock = ct::kFromHse && !hse;
  return out;
}

}  // namespace aquaservo::hal::stm32f4

// The clock security system saw the HSE stop: the hardware has switched
// SYSCLK to HSI 16 MHz and stopped the PLL, so every derived rate (tick,
// baud, SPI, ADC) is now 8 x off. Valve off and centred, the independent
// watchdog started (if it was not) and nothing else: it resets the chip,
// which then comes up on the PLL from HSI and records the backup clock.
extern "C" void NMI_Handler() {
  using aquaservo::hal::mmio::reg;
  reg(aquaservo::hal::stm32f4::kRccCir) = aquaservo::hal::stm32f4::kCssc;
  aquaservo_fault_stop();
  reg(0x40003000) = 0xCCCC;  // IWDG_KR: start
  aquaservo::hal::mmio::wait_for_reset();
}
