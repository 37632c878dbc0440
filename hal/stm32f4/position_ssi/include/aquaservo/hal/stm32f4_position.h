// Position front end of this STM32F4 image: a magnetostrictive transducer
// with an SSI interface, read over SPI1 (AQUASERVO_STM32_POSITION_SENSOR=ssi).
// The other front end (position_analog/) has a header of the same name;
// CMake puts exactly one on the include path.
#pragma once

#include "aquaservo/hal/stm32f4_front_end_settings.h"

namespace aquaservo::hal::stm32f4 {

/// NVIC line of the tick: TIM2 update (RM0090 table 61); the interrupt
/// clocks one SSI frame in and runs the loop.
inline constexpr unsigned kPositionIrq = 28;
/// Scaling of the codes this front end hands the loop (kSsiPositionAdc).
inline constexpr AdcScale kPositionScale = kSsiPositionAdc;
/// Time from the tick's trigger (TIM2 update) to its interrupt, ns: the
/// update interrupt is the tick.
inline constexpr std::uint32_t kTickAfterTriggerNs = 0;
/// Front-end name for the documentation and logs.
inline constexpr const char* kPositionFrontEnd = "SSI over SPI1";

/// SPI1 master on PA5 (SCK) / PA6 (MISO), 16-bit words, CPOL 1, CPHA 0,
/// kSsiClockHz; TIM2 update interrupt enabled. Main context, once.
void position_init();
/// Nothing is left over between frames; present for the common backend.
void position_clear_stale();

}  // namespace aquaservo::hal::stm32f4
