// Converter scalings of the STM32F407 board and its analogue front end
// (docs/target.md, "Analogue front end"). Every number derives from a
// named component value, so a board revision changes one line.
#pragma once

#include <cstdint>

#include "aquaservo/hal/converters.h"

namespace aquaservo::hal::stm32f4 {

inline constexpr float kVrefV = 3.3f;        ///< VREF+ = VDDA
inline constexpr float kAdcFullScale = 4095.0f;  ///< 12-bit converters

// Position: a 4-20 mA transducer over the 0.5 m stroke into a 150 ohm
// shunt, 0.6-3.0 V at ADC1_IN1 (PA1). The live zero turns a broken wire
// (0 mA) or a shorted loop into an out-of-range code; NAMUR NE 43 limits
// 3.8 mA and 20.5 mA bound the valid codes.
inline constexpr float kShuntOhm = 150.0f;  ///< burden resistor of the 4-20 mA loop, ohm
inline constexpr float kStrokeM = 0.5f;  ///< transducer span: 4 mA at 0 m, 20 mA at the full stroke
/// ADC code (fractional) of a loop current in amperes across the shunt.
constexpr float current_to_code(float amps) { return amps * kShuntOhm / kVrefV * kAdcFullScale; }
inline constexpr float kCodeAt4mA = current_to_code(0.004f);   ///< position 0 m
inline constexpr float kCodeAt20mA = current_to_code(0.020f);  ///< position kStrokeM
inline constexpr float kMetresPerCount = kStrokeM / (kCodeAt20mA - kCodeAt4mA);  ///< m per ADC count
/// The position converter as the loop sees it.
inline constexpr AdcScale kPositionAdc{
    kMetresPerCount, -kCodeAt4mA * kMetresPerCount,
    static_cast<std::int32_t>(current_to_code(0.0038f)),
    static_cast<std::int32_t>(current_to_code(0.0205f))};

/// The position converter when every tick sums n conversions (hardware
/// oversampling, docs/target.md): the loop gets the sum, so the scaling
/// divides the step by n and multiplies the valid range by n. n = 1, 4, 16:
/// a power of two, so metres_per_count / n is exact and the average costs
/// no rounding. Pure.
constexpr AdcScale oversampled(const AdcScale& a, int n) {
  return {a.metres_per_count / static_cast<float>(n), a.offset_m, a.min_code * n, a.max_code * n};
}

/// True for the oversampling factors the board supports.
constexpr bool valid_oversampling(int n) { return n == 1 || n == 4 || n == 16; }

// Valve: DAC1_OUT1 (PA4) with its output buffer on swings 0.2 V to
// VDDA - 0.2 V (DS8626). A difference amplifier centred at VREF/2 with
// gain 20 V / 2.9 V maps that swing onto the valve card's +/-10 V, so the
// closed centre is code 2048 and +/-10 V are the codes of 0.2 V / 3.1 V.
inline constexpr float kDacMinV = 0.2f;  ///< DAC output for -10 V at the valve card (buffer headroom)
inline constexpr float kDacMaxV = kVrefV - 0.2f;  ///< DAC output for +10 V at the valve card
/// 12-bit DAC code of an output voltage at the STM32 pin, rounded.
constexpr std::int32_t volts_to_dac_code(float v) {
  return static_cast<std::int32_t>(v / kVrefV * kAdcFullScale + 0.5f);
}
inline constexpr std::int32_t kDacMinCode = volts_to_dac_code(kDacMinV);  ///< code for -10 V
inline constexpr std::int32_t kDacMaxCode = volts_to_dac_code(kDacMaxV);  ///< code for +10 V
/// The valve converter as the loop sees it.
inline constexpr DacScale kValveDac{static_cast<float>(kDacMaxCode - kDacMinCode) / 20.0f, 2048,
                                    kDacMinCode, kDacMaxCode};

// Valve read-back: PA4 is DAC1_OUT1 and also ADC12_IN4 (DS8626 pin
// table), so ADC2 converts the voltage the DAC actually puts on the pin.
// A healthy pair differs from the code written by at most the sum of the
// converters' worst-case errors (DS8626, DAC and ADC characteristics,
// 12 bit, VREF+ = 3.3 V), in DAC counts:
inline constexpr std::int32_t kDacOffsetLsb = 12;     ///< DAC offset, buffer on: +-10 mV (+-12 LSB)
inline constexpr float kDacGainError = 0.005f;       ///< DAC gain error +-0.5 % (of the code)
inline constexpr std::int32_t kDacInlLsb = 4;         ///< DAC integral non-linearity, 12 bit
inline constexpr std::int32_t kAdcTotalErrorLsb = 5;  ///< ADC total unadjusted error (offset, gain, INL)
/// ADC and DAC LSBs differ (VREF+/4096 against VREF+/4095) and both codes
/// are rounded: one count.
inline constexpr std::int32_t kReadbackRoundingLsb = 1;
/// DAC code (of the DAC's VREF+/4095 step) of an ADC conversion of PA4
/// (VREF+/4096 step), rounded; pure, interrupt-safe: one multiply, one shift.
constexpr std::int32_t adc_to_dac_code(std::uint32_t adc_code) {
  return static_cast<std::int32_t>(((adc_code & 0xFFFu) * 4095u + 2048u) >> 12);
}
/// Worst-case |read-back - written| of a healthy part over the valve's
/// code range (the gain error at the highest code, rounded up): 42 counts,
/// 0.23 V at the valve card. A stuck, open or shorted output is further off.
inline constexpr std::int32_t kValveReadbackToleranceCodes =
    kDacOffsetLsb + static_cast<std::int32_t>(kDacGainError * static_cast<float>(kDacMaxCode) + 0.999f) +
    kDacInlLsb + kAdcTotalErrorLsb + kReadbackRoundingLsb;
static_assert(kValveReadbackToleranceCodes == 42);

static_assert(kPositionAdc.min_code > 0 && kPositionAdc.max_code < 4095);
static_assert(kValveDac.min_code == 248 && kValveDac.max_code == 3847);

}  // namespace aquaservo::hal::stm32f4
