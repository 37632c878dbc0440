// Reset entry of the Cortex-M0 image (ARMv6-M, no FPU): nothing to switch
// on before C++ runs, so it goes straight to the shared reset path
// (reset.cc). Float, where any is left, is libgcc's soft-float.
#include "cortex_m.h"

extern "C" [[noreturn]] void reset_continue();

extern "C" [[gnu::used]] void Reset_Handler() { reset_continue(); }
