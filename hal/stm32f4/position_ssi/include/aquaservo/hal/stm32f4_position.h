// Position front end of this STM32F4 image: a magnetostrictive transducer
// with an SSI interface, read over SPI1 (AQUASERVO_STM32_POSITION_SENSOR=ssi).
// The other front end (position_analog/) has a header of the same name;
// CMake puts exactly one on the include path.
#pragma once

#include "aquaservo/hal/stm32f4_front_end_settings.h"

namespace aquaservo::hal::stm32f4 {

/// NVIC line of the tick: DMA2 stream 2 (SPI1 RX) transfer complete
/// (RM0090 table 61), raised when a whole SSI frame is in memory.
inline constexpr unsigned kPositionIrq = 58;
/// NVIC line that starts each frame: TIM2 update, 1 kHz.
inline constexpr unsigned kPositionStartIrq = 28;
/// Its handler (a few register writes: the frame is clocked by DMA).
extern "C" void Position_Start_IRQHandler();
inline constexpr void (*kPositionStartHandler)() = Position_Start_IRQHandler;
/// This front end has a start interrupt.
inline constexpr bool kHasPositionStart = true;
/// Scaling of the codes this front end hands the loop (kSsiPositionAdc).
inline constexpr AdcScale kPositionScale = kSsiPositionAdc;
/// Time from the tick's trigger (TIM2 update) to its interrupt, ns: the
/// 32-clock frame.
inline constexpr std::uint32_t kTickAfterTriggerNs = kSsiFrameNs;
/// Front-end name for the documentation and logs.
inline constexpr const char* kPositionFrontEnd = "SSI over SPI1";

/// SPI1 master on PA5 (SCK) / PA6 (MISO), 16-bit words, CPOL 1, CPHA 0,
/// kSsiClockHz; DMA2 streams 2/3 addressed; TIM2 update interrupt enabled.
/// Main context, once.
void position_init();
/// Drops a frame that completed while the tick was masked (stream 2's
/// flags, then the NVIC latch). Main context, tick interrupt masked.
void position_clear_stale();

}  // namespace aquaservo::hal::stm32f4
