// Position front end of this STM32F4 image: the 4-20 mA transmitter into
// ADC1, oversampled (AQUASERVO_STM32_POSITION_SENSOR=analog). The other
// front end (position_ssi/) has a header of the same name; CMake puts
// exactly one on the include path, so firmware code never tests which.
#pragma once

#include "aquaservo/hal/stm32f4_front_end_settings.h"

namespace aquaservo::hal::stm32f4 {

/// NVIC line of the tick: DMA2 stream 0 transfer complete (RM0090 table 61),
/// raised when the n conversions of one trigger are in memory.
inline constexpr unsigned kPositionIrq = 56;
/// No separate interrupt starts a sample (TIM2 TRGO starts the ADC in hardware).
inline constexpr unsigned kPositionStartIrq = 0;
inline constexpr void (*kPositionStartHandler)() = nullptr;
inline constexpr bool kHasPositionStart = false;
/// Scaling of the codes this front end hands the loop.
inline constexpr AdcScale kPositionScale = kAnalogPositionAdc;
/// Time from the tick's trigger (TIM2 update) to its interrupt: the
/// sequence's conversions, ns.
inline constexpr std::uint32_t kTickAfterTriggerNs = kAnalogAcquisitionNs;
/// Front-end name for the documentation and logs.
inline constexpr const char* kPositionFrontEnd = "analog 4-20 mA, ADC1 + DMA2";

/// Pins, ADC1 regular sequence of kOversampling conversions of IN1 (PA1)
/// on TIM2 TRGO, DMA2 stream 0 double-buffered (one buffer per sequence,
/// alternating). Main context, once.
void position_init();
/// Drops a result that completed while the tick was masked (clears the
/// ADC overrun flag). Main context, tick interrupt masked.
void position_clear_stale();

}  // namespace aquaservo::hal::stm32f4
