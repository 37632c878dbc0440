// Clock set-up of the STM32F407 board: the PLL and bus clocks of
// stm32f4_clock_tree.h, and the clock security system's NMI.
#pragma once

#include <cstdint>

extern "C" {
/// Clock security system (HSE failure): valve safe, watchdog started, wait for the reset.
void NMI_Handler();
/// The backend's safe state (stm32f4_backend.cc).
void aquaservo_fault_stop();
}

namespace aquaservo::hal::stm32f4 {

/// What clock_init() achieved.
struct ClockSetup {
  bool running = false;       ///< SYSCLK is the PLL at clock::kSysclkHz
  bool backup_clock = false;  ///< hse build, but the crystal did not start: PLL from HSI
};

/// HSE (bounded wait) or HSI into the PLL, flash wait states, bus
/// prescalers, switch, CSS on when the HSE runs. Main context, first thing
/// in init().
ClockSetup clock_init();

}  // namespace aquaservo::hal::stm32f4
