// Vector table of the STM32F407 (RM0090 table 61: 16 core exceptions and
// 82 peripheral interrupts). Only the position front end's interrupts have
// their own handlers: the one that runs the control tick
// (Position_IRQHandler, on the line kPositionIrq of the image's
// stm32f4_position.h: DMA2 stream 0 for the analog front end, DMA2 stream
// 2 for SSI) and, for SSI, the TIM2 update that starts each frame
// (kPositionStartHandler); every fault and unexpected interrupt
// lands in Default_Handler, which makes the valve safe and waits for the
// independent watchdog to reset the chip.
#include "cortex_m.h"
#include "aquaservo/hal/stm32f4_position.h"

extern "C" char __stack_top[];
extern "C" void Position_IRQHandler();
extern "C" void NMI_Handler();  // clock security system (stm32f4_clock.cc)

namespace {

namespace cm = aquaservo::cortex_m;
constexpr unsigned kExternalIrqs = 82;

constexpr cm::VectorTable<kExternalIrqs> make_table(void* sp) {
  cm::VectorTable<kExternalIrqs> t = cm::default_vectors<kExternalIrqs>(sp);
  t.handlers[1] = NMI_Handler;  // exception 2
  t.handlers[cm::irq_slot(aquaservo::hal::stm32f4::kPositionIrq)] = Position_IRQHandler;
  if (aquaservo::hal::stm32f4::kHasPositionStart)
    t.handlers[cm::irq_slot(aquaservo::hal::stm32f4::kPositionStartIrq)] =
        aquaservo::hal::stm32f4::kPositionStartHandler;
  return t;
}

}  // namespace

// constinit: the table must be in flash, not built at run time.
extern "C" [[gnu::used, gnu::section(".isr_vector")]] constinit const
    cm::VectorTable<kExternalIrqs> g_vectors = make_table(__stack_top);
