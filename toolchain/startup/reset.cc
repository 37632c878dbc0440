// Reset handler shared by every Cortex-M4F image.
#include <cstdint>

#include "cortex_m.h"

extern "C" {
extern std::uint32_t __data_load[], __data_start[], __data_end[];
extern std::uint32_t __bss_start[], __bss_end[];
using InitFn = void (*)();
extern InitFn __init_array_start[], __init_array_end[];
// C++ forbids calling main(); the application's main under another name.
int application_main() asm("main");
[[noreturn]] void reset_continue();
}

// The FPU must be on before the first floating-point instruction, and the
// compiler may schedule one anywhere in C++ code, so this part is assembly:
// CPACR CP10/CP11 full access, barriers, then FPSCR = 0 (round to nearest,
// no flush-to-zero, no default NaN) so float rounds exactly as on the host.
// The register address is an "i" operand (%c prints it bare): no register
// is allocated, which a naked function could not provide.
extern "C" [[gnu::naked, gnu::used]] void Reset_Handler() {
  asm volatile(
      "ldr r0, =%c0\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "movs r1, #0\n"
      "vmsr fpscr, r1\n"
      "b reset_continue\n"
      :
      : "i"(aquaservo::cortex_m::kCpacr));
}

extern "C" [[gnu::used]] void reset_continue() {
  std::uint32_t* src = __data_load;
  for (std::uint32_t* dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = __bss_start; dst < __bss_end;) *dst++ = 0;
  for (InitFn* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  application_main();
  for (;;) Default_Handler();
}

extern "C" [[gnu::weak]] void aquaservo_fault_stop() {}

extern "C" [[gnu::used]] void Default_Handler() {
  aquaservo_fault_stop();
  for (;;) asm volatile("wfi");
}
