// Register access of the STM32F4 backend, target build: every register is
// the fixed address RM0090 gives it. The host build puts another header of
// the same name on the include path (mmio_model/: the register model of
// tests/stm32f4_model), chosen in hal/stm32f4/CMakeLists.txt, so the same
// backend sources run against the model; firmware code never sees either.
#pragma once

#include <cstdint>

/// Places a function in RAM (.ramfunc, copied with .data at reset): code
/// that must keep running while the single-bank flash erases or programs.
/// long_call: RAM is out of reach of a bl from flash.
#define AQUASERVO_RAMFUNC [[gnu::section(".ramfunc"), gnu::noinline, gnu::long_call]]

namespace aquaservo::hal::mmio {

/// A memory-mapped 32-bit register at a fixed address. always_inline: a
/// RAM function must not call back into flash for its register accesses.
[[gnu::always_inline]] inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

/// A memory-mapped 8-bit register (the NVIC priority bytes): strb/ldrb,
/// never a 32-bit store to an address that is not a multiple of 4.
[[gnu::always_inline]] inline volatile std::uint8_t& reg8(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint8_t*>(address);
}

/// Bus address of a RAM object, for a DMA address register.
inline std::uint32_t address_of(const volatile void* p) {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(p));
}

/// Completes every earlier memory access before the next one (a clock
/// enable before the first access to the peripheral, a mask before the
/// code it protects).
[[gnu::always_inline]] inline void barrier() { asm volatile("dsb\n isb" ::: "memory"); }

/// Waits for the reset that ends a fatal handler (the NMI's): spins
/// without refreshing anything until the started IWDG resets the chip.
[[noreturn]] inline void wait_for_reset() {
  for (;;) {
  }
}

/// Marks a scope whose code runs from RAM (for the host model, which
/// stalls flash-resident code while the flash is busy); nothing here: the
/// function carries AQUASERVO_RAMFUNC.
struct RamCode {};

}  // namespace aquaservo::hal::mmio
