// Register map of the STM32F407 as the register model sees it (RM0090
// rev 19: memory map, RCC, DMA flag layout, flash sectors), shared by the
// model's two halves (stm32f4_model.cc: time, events, interrupts;
// stm32f4_model_regs.cc: register reads and writes).
#pragma once

#include <cstdint>

namespace aquaservo::stm32model::detail {

inline constexpr std::uintptr_t kRcc = 0x40023800, kFlash = 0x40023C00, kPwr = 0x40007000;
inline constexpr std::uintptr_t kGpio[3] = {0x40020000, 0x40020400, 0x40020800};
inline constexpr std::uintptr_t kTim2 = 0x40000000, kDac = 0x40007400, kIwdg = 0x40003000;
inline constexpr std::uintptr_t kUsart2 = 0x40004400, kSpi1 = 0x40013000, kAdc1 = 0x40012000,
                                 kAdc2 = 0x40012100;
inline constexpr std::uintptr_t kDma[2] = {0x40026000, 0x40026400};
inline constexpr std::uintptr_t kNvic = 0xE000E100, kDwt = 0xE0001000, kDemcr = 0xE000EDFC;
inline constexpr std::uintptr_t kFlashMem = 0x08000000;
inline constexpr std::uint32_t kTcif = 1u << 5, kHtif = 1u << 4, kTeif = 1u << 3;

// Flag offset of a stream in LISR/HISR (10.5.1): 0, 6, 16, 22.
constexpr unsigned flag_shift(unsigned s) { return (s % 4 == 0) ? 0 : (s % 4 == 1) ? 6 : (s % 4 == 2) ? 16 : 22; }

// Sector base and size (3.3, table 5): 4 x 16 KiB, 64 KiB, 7 x 128 KiB.
inline std::uint32_t sector_base(unsigned s) {
  return s < 4 ? s * 0x4000u : s == 4 ? 0x10000u : (s - 4) * 0x20000u;
}
inline std::uint32_t sector_size(unsigned s) { return s < 4 ? 0x4000u : s == 4 ? 0x10000u : 0x20000u; }


}  // namespace aquaservo::stm32model::detail
