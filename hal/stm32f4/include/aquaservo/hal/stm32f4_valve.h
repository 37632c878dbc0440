// The STM32F4 backend's valve outputs (stm32f4_valve.cc): the command on
// DAC channel 1 (PA4), the valve-card enable on PB0, and their read-backs
// from the pins - PB0's input register, and PA4 converted by ADC2.
#pragma once

#include <cstdint>

namespace aquaservo::hal::stm32f4 {

/// PB0 low and the DAC holding the closed centre (2048): the safe state.
/// Any context (init, link-mode entry, the fault and NMI handlers).
void valve_safe();
/// Safe state first, then PB0 an output and PA4 analog, DAC channel 1 on
/// (buffer on), and ADC2 converting PA4 (IN4) once per TIM2 trigger.
/// Main context, once, with the GPIO, DAC and ADC2 clocks on.
void valve_init();
/// Starts one ADC2 conversion of PA4 by software (link mode: TIM2 stopped).
void valve_readback_start();
/// The DAC code ADC2 last measured on PA4 (adc_to_dac_code). wait: poll
/// the end of a conversion started by valve_readback_start() first (one
/// conversion, 4.25 us; bounded). Interrupt-safe.
std::int32_t valve_readback_code(bool wait);
/// PB0's level at the pin (its input register).
bool valve_enable_pin();

}  // namespace aquaservo::hal::stm32f4
