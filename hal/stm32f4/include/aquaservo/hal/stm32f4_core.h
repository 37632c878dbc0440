// Cortex-M4 core registers the STM32F4 backend uses (ARMv7-M ARM, PM0214),
// through the backend's register seam (stm32f4_mmio.h), so the register
// model on the host sees them as well.
#pragma once

#include <cstdint>

#include "aquaservo/hal/stm32f4_mmio.h"

namespace aquaservo::hal::stm32f4 {

inline constexpr std::uintptr_t kNvicIser = 0xE000E100;  ///< interrupt set-enable, 8 words
inline constexpr std::uintptr_t kNvicIcer = 0xE000E180;  ///< interrupt clear-enable
inline constexpr std::uintptr_t kNvicIcpr = 0xE000E280;  ///< interrupt clear-pending
inline constexpr std::uintptr_t kNvicIpr = 0xE000E400;   ///< priority bytes, one per line
inline constexpr std::uintptr_t kDemcr = 0xE000EDFC;     ///< debug exception and monitor control
inline constexpr std::uintptr_t kDwtCtrl = 0xE0001000;   ///< DWT control (CYCCNTENA, bit 0)
inline constexpr std::uintptr_t kDwtCyccnt = 0xE0001004; ///< DWT cycle counter

/// Enables external interrupt irq in the NVIC.
inline void nvic_enable(unsigned irq) { mmio::reg(kNvicIser + 4 * (irq / 32)) = 1u << (irq % 32); }
/// Disables external interrupt irq; the barrier makes the mask effective
/// before the next instruction (no tick after this returns).
inline void nvic_disable(unsigned irq) {
  mmio::reg(kNvicIcer + 4 * (irq / 32)) = 1u << (irq % 32);
  mmio::barrier();
}
/// Clears irq's pending latch. A level source still asserted pends again
/// at once, so clear the source first.
inline void nvic_clear_pending(unsigned irq) { mmio::reg(kNvicIcpr + 4 * (irq / 32)) = 1u << (irq % 32); }
/// Sets irq's priority byte (byte access: PM0214 NVIC_IPRn).
inline void nvic_priority(unsigned irq, std::uint8_t p) { mmio::reg8(kNvicIpr + irq) = p; }

/// Sets a GPIO pin's MODER field (00 input, 01 output, 10 alternate
/// function, 11 analog) by read-modify-write; main context.
inline void gpio_mode(std::uintptr_t port, unsigned pin, std::uint32_t mode) {
  std::uint32_t m = mmio::reg(port);  // MODER at offset 0
  m &= ~(3u << (2 * pin));
  m |= mode << (2 * pin);
  mmio::reg(port) = m;
}

}  // namespace aquaservo::hal::stm32f4
