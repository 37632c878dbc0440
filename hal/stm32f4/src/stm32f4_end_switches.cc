// End-of-stroke switches on PC0/PC1 (RM0090 8.4: GPIO registers).
#include "aquaservo/hal/stm32f4_end_switches.h"

#include "aquaservo/hal/stm32f4_core.h"
#include "aquaservo/hal/stm32f4_mmio.h"

namespace aquaservo::hal::stm32f4 {
namespace {

using mmio::reg;

constexpr std::uintptr_t kGpioc = 0x40020800;
constexpr std::uintptr_t kPupdr = 0x0C, kIdr = 0x10;
constexpr std::uint32_t kModeInput = 0, kPullUp = 1;
constexpr unsigned kLowPin = 0;   // PC0: the switch at stroke_min_m
constexpr unsigned kHighPin = 1;  // PC1: the switch at stroke_max_m

}  // namespace

void end_switches_init() {
  gpio_mode(kGpioc, kLowPin, kModeInput);
  gpio_mode(kGpioc, kHighPin, kModeInput);
  reg(kGpioc + kPupdr) = (reg(kGpioc + kPupdr) & ~((3u << (2 * kLowPin)) | (3u << (2 * kHighPin)))) |
                         (kPullUp << (2 * kLowPin)) | (kPullUp << (2 * kHighPin));
}

EndSwitches end_switches_read(bool link_mode) {
  if (link_mode) return {};
  const std::uint32_t idr = reg(kGpioc + kIdr);
  return {(idr & (1u << kLowPin)) != 0, (idr & (1u << kHighPin)) != 0};
}

}  // namespace aquaservo::hal::stm32f4
