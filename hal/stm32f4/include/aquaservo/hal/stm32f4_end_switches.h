// The STM32F407 board's end-of-stroke switches: PC0 (at stroke_min_m) and
// PC1 (at stroke_max_m), inputs with the internal pull-up, each wired to a
// normally-closed contact to ground. A closed contact reads 0 (healthy);
// an actuated switch or a broken wire lets the pull-up win, 1 = tripped
// (fail-safe). PC0/PC1 are free of the link (PA2/PA3), the valve (PA4,
// PB0), the analog front end (PA1) and SPI1 (PA5-PA7).
#pragma once

#include "aquaservo/hal/end_switches.h"

namespace aquaservo::hal::stm32f4 {

/// GPIOC on (RCC_AHB1ENR must already have GPIOCEN), PC0 and PC1 inputs
/// pulled up. Main context, init.
void end_switches_init();

/// Both switches from GPIOC's input register; link mode (the plant is on
/// the host and the valve enable stays low): both open. Tick context.
EndSwitches end_switches_read(bool link_mode);

}  // namespace aquaservo::hal::stm32f4
