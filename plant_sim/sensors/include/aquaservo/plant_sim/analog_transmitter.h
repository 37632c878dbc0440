// The 4-20 mA position transmitter and the STM32F4 board's ADC path
// (hal/stm32f4/front_end/.../stm32f4_scaling.h), conversion by conversion,
// so the simulator hands the loop the same summed codes the board does.
#pragma once

#include <cstdint>

#include "aquaservo/plant_sim/noise.h"

namespace aquaservo::plant_sim {

/// Transmitter output range (NAMUR NE 43): it follows the position
/// linearly from 3.8 to 20.5 mA, i.e. 6.25 mm before and 15.6 mm beyond
/// the 0..0.5 m span, so a piston that leaves the span is reported where
/// it is, never clamped to the span's end.
inline constexpr double kTransmitterMinMa = 3.8;
inline constexpr double kTransmitterMaxMa = 20.5;
/// Beyond that range the transmitter signals a failure (NE 43: <= 3.6 mA or
/// >= 21 mA); these are the currents it drives then. The board's NAMUR
/// check rejects both codes, so the loop faults.
inline constexpr double kFailureLowMa = 3.5;
inline constexpr double kFailureHighMa = 21.5;

/// Loop current in mA the transmitter drives for position y_m.
double transmitter_current_ma(double y_m);

/// One 12-bit conversion of loop current i_ma across the shunt: nearest
/// code of the pin voltage plus noise_lsb (rms) of converter noise,
/// clamped to 0..4095 (the converter's own rails).
std::int32_t adc_conversion(double i_ma, double noise_lsb, GaussianNoise& noise);

/// Sum of n conversions of the same current, as the board's tick
/// interrupt sums its DMA buffer (the conversions of one tick take
/// 136 us; the piston moves at most 14 um, 0.08 LSB, meanwhile).
std::int32_t oversampled_code(double i_ma, int n, double noise_lsb, GaussianNoise& noise);

}  // namespace aquaservo::plant_sim
