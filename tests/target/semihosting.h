// Semihosting calls of the bare-metal counting images (tests/target/*_cost.cc,
// supervisor_census.cc): text to the host's console and the exit that ends
// QEMU. Test images only: the firmware never uses semihosting. Not
// interrupt-safe (a breakpoint the debugger or QEMU serves).
#pragma once

#include <cstdint>

namespace semi {

/// Writes the NUL-terminated text s to the host console (SYS_WRITE0).
inline void put(const char* s) {
  register int op asm("r0") = 0x04;
  register const char* arg asm("r1") = s;
  asm volatile("bkpt 0xab" : "+r"(op) : "r"(arg) : "memory");
}

/// Writes v in decimal.
inline void put_uint(std::uint32_t v) {
  char buf[11];
  char* p = buf + sizeof buf;
  *--p = '\0';
  do {
    *--p = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  put(p);
}

/// Writes v in decimal, with its sign when negative.
inline void put_int(std::int32_t v) {
  if (v < 0) put("-");
  put_uint(v < 0 ? 0u - static_cast<std::uint32_t>(v) : static_cast<std::uint32_t>(v));
}

/// Ends the run: SYS_EXIT with ADP_Stopped_ApplicationExit (QEMU exits 0).
[[noreturn]] inline void exit() {
  register int op asm("r0") = 0x18;
  register int why asm("r1") = 0x20026;
  asm volatile("bkpt 0xab" : : "r"(op), "r"(why) : "memory");
  for (;;) {}
}

}  // namespace semi
