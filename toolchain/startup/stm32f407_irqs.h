// STM32F407 interrupt numbers (RM0090 table 61), shared by the vector table
// and the board backend so both name the same line.
#pragma once

namespace aquaservo::stm32f407 {

/// ADC1/ADC2/ADC3 global interrupt: runs the control tick.
inline constexpr unsigned kAdcIrq = 18;

}  // namespace aquaservo::stm32f407
