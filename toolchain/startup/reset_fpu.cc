// Reset entry of the Cortex-M4F images (ARMv7E-M with FPv4-SP): the FPU
// on and its rounding pinned, then the shared reset path (reset.cc).
#include "cortex_m.h"

extern "C" [[noreturn]] void reset_continue();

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

