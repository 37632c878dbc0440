// Register access of the STM32F4 backend, host build: every register
// access goes to the register model (tests/stm32f4_model/stm32f4_model.h),
// which gives the peripherals their side effects and their timing. The
// target build has a header of the same name (mmio_target/) with fixed
// addresses; hal/stm32f4/CMakeLists.txt picks one.
#pragma once

#include <cstdint>

/// No section on the host; RamCode tells the model instead.
#define AQUASERVO_RAMFUNC

namespace aquaservo::hal::mmio {

/// The model's side of the seam (defined in tests/stm32f4_model).
std::uint32_t model_read(std::uintptr_t address, unsigned bytes);
void model_write(std::uintptr_t address, std::uint32_t value, unsigned bytes);
std::uint32_t model_address_of(const volatile void* p);
void model_barrier();
void model_ram_code(bool enter);
void model_wait_for_reset();

/// A register as an lvalue: reads and writes go to the model.
template <unsigned Bytes, class T>
class Reg {
 public:
  explicit Reg(std::uintptr_t a) : a_(a) {}
  operator T() const { return static_cast<T>(model_read(a_, Bytes)); }
  Reg& operator=(std::uint32_t v) { model_write(a_, v, Bytes); return *this; }
  Reg& operator|=(std::uint32_t v) { return *this = static_cast<std::uint32_t>(*this) | v; }
  Reg& operator&=(std::uint32_t v) { return *this = static_cast<std::uint32_t>(*this) & v; }

 private:
  std::uintptr_t a_;
};

/// A 32-bit register of the model.
inline Reg<4, std::uint32_t> reg(std::uintptr_t address) { return Reg<4, std::uint32_t>(address); }
/// An 8-bit register of the model (NVIC priority bytes).
inline Reg<1, std::uint8_t> reg8(std::uintptr_t address) { return Reg<1, std::uint8_t>(address); }
/// A 32-bit bus address the model's DMA maps back to p.
inline std::uint32_t address_of(const volatile void* p) { return model_address_of(p); }
/// A barrier costs the model a few cycles (and lets a pending interrupt in).
inline void barrier() { model_barrier(); }

/// Waits for the reset that ends a fatal handler (the NMI's): the model
/// lets time pass, taking no interrupt, until its IWDG expires, then
/// returns to the test (the target never returns).
inline void wait_for_reset() { model_wait_for_reset(); }

/// While alive, the code runs from RAM: the model does not stall it on a
/// busy flash.
struct RamCode {
  RamCode() { model_ram_code(true); }
  ~RamCode() { model_ram_code(false); }
  RamCode(const RamCode&) = delete;
  RamCode& operator=(const RamCode&) = delete;
};

}  // namespace aquaservo::hal::mmio
