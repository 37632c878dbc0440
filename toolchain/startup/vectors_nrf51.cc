// Vector table of the nRF51822 (QEMU microbit): Cortex-M0 with 32
// external interrupts (nRF51 RM v3.0, "Instantiation"). The PIL image
// polls its UART, so every entry but reset goes to Default_Handler.
#include "cortex_m.h"

extern "C" char __stack_top[];

// constinit: the table must be in the image, not built at run time.
extern "C" [[gnu::used, gnu::section(".isr_vector")]] constinit const
    aquaservo::cortex_m::VectorTable<32> g_vectors =
        aquaservo::cortex_m::default_vectors<32>(__stack_top);
