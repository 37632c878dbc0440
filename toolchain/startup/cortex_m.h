// Cortex-M4 core registers used by the startup code and the backends
// (ARMv7-M Architecture Reference Manual, System Control Space).
#pragma once

#include <cstdint>

extern "C" {
/// Reset entry: FPU on, .data copied, .bss zeroed, constructors, main().
void Reset_Handler();
/// Every exception and interrupt without its own handler: makes the board
/// safe (aquaservo_fault_stop) and waits for the watchdog.
void Default_Handler();
/// Drives the outputs to their safe state; each board backend overrides
/// this weak default (which does nothing) with its own.
void aquaservo_fault_stop();
}

namespace aquaservo::cortex_m {

/// A memory-mapped 32-bit register at a fixed address.
inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

/// A memory-mapped 8-bit register, for byte-accessible fields such as the
/// NVIC priority bytes (PM0214, NVIC_IPRx). A 32-bit store to a byte
/// address that is not a multiple of 4 would be an unaligned access to the
/// Strongly-ordered PPB, which ARMv7-M leaves UNPREDICTABLE; through this
/// reference the compiler emits strb/ldrb. Any context.
inline volatile std::uint8_t& reg8(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint8_t*>(address);
}

inline constexpr std::uintptr_t kCpacr = 0xE000ED88;   ///< coprocessor access control
inline constexpr std::uintptr_t kNvicIser = 0xE000E100;  ///< interrupt set-enable, 8 words
inline constexpr std::uintptr_t kNvicIcer = 0xE000E180;  ///< interrupt clear-enable, 8 words
inline constexpr std::uintptr_t kNvicIpr = 0xE000E400;   ///< priority bytes
inline constexpr std::uintptr_t kDemcr = 0xE000EDFC;   ///< debug exception and monitor control
inline constexpr std::uintptr_t kDwtCtrl = 0xE0001000;   ///< DWT control (CYCCNTENA, bit 0)
inline constexpr std::uintptr_t kDwtCyccnt = 0xE0001004; ///< DWT cycle counter

/// Enables external interrupt irq in the NVIC.
inline void nvic_enable(unsigned irq) { reg(kNvicIser + 4 * (irq / 32)) = 1u << (irq % 32); }
/// Disables external interrupt irq in the NVIC.
inline void nvic_disable(unsigned irq) {
  reg(kNvicIcer + 4 * (irq / 32)) = 1u << (irq % 32);
  asm volatile("dsb\n isb" ::: "memory");
}

/// Exception entry point.
using Handler = void (*)();

/// Vector table layout: initial stack pointer, the 15 system exceptions
/// (reset first), then the external interrupts.
template <unsigned ExternalIrqs>
struct VectorTable {
  void* initial_sp;
  Handler handlers[15 + ExternalIrqs];
};

/// Index in VectorTable::handlers of external interrupt irq.
constexpr unsigned irq_slot(unsigned irq) { return 15 + irq; }

/// A table that sends everything but reset to Default_Handler; boards
/// then fill in the interrupts they use. Reserved system slots keep
/// Default_Handler, harmless since they are never taken.
template <unsigned ExternalIrqs>
constexpr VectorTable<ExternalIrqs> default_vectors(void* initial_sp) {
  VectorTable<ExternalIrqs> t{};
  t.initial_sp = initial_sp;
  for (Handler& h : t.handlers) h = Default_Handler;
  t.handlers[0] = Reset_Handler;
  return t;
}

}  // namespace aquaservo::cortex_m
