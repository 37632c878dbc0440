// Reset path shared by every Cortex-M image: the core-specific
// Reset_Handler (reset_fpu.cc on the M4F, reset_armv6m.cc on the M0) ends
// in reset_continue(), which copies .data, zeroes .bss, runs the static
// constructors and calls main().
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
