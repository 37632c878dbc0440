// Valve outputs of the STM32F407 board and their read-backs (RM0090 rev
// 19, DS8626). Part of the STM32F4 backend (stm32f4_backend.h).
//
// The command: DAC channel 1, 12 bit right-aligned (DHR12R1), output
// buffer on, on PA4; the difference amplifier after it maps 0.2-3.1 V
// onto the valve card's +-10 V (stm32f4_scaling.h). The enable: PB0,
// push-pull, driven low before it becomes an output.
//
// Read-backs that see the pins (issue 21): the enable from PB0's input
// register, which follows the pin (a short or a dead driver pulls it away
// from the output latch); the command from PA4 itself, which is also
// ADC12_IN4: ADC2 converts it once per TIM2 trigger (the same TRGO that
// starts the analog image's ADC1 sequence; ADC2 is otherwise unused and
// independent, so the position sequence's timing is untouched; on the SSI
// image the ADCs are free). The conversion ends 4.25 us after the trigger,
// long before the tick that reads it, and measures what the previous tick
// wrote - the code the supervisor compares it with. Its tolerance is the
// converters' worst-case error (kValveReadbackToleranceCodes, 42 counts).
// Link mode stops TIM2: each host sample starts a conversion by software.
#include "aquaservo/hal/stm32f4_valve.h"

#include "aquaservo/hal/stm32f4_core.h"
#include "aquaservo/hal/stm32f4_scaling.h"

namespace aquaservo::hal::stm32f4 {
namespace {

using mmio::reg;

constexpr std::uintptr_t kGpioa = 0x40020000, kGpiob = 0x40020400;
constexpr std::uintptr_t kIdr = 0x10, kBsrr = 0x18;
constexpr std::uint32_t kModeOutput = 1, kModeAnalog = 3;
constexpr unsigned kValveEnablePin = 0;  // PB0
constexpr unsigned kValveCommandPin = 4;  // PA4 = DAC_OUT1 = ADC12_IN4

// DAC (14.5)
constexpr std::uintptr_t kDac = 0x40007400;
constexpr std::uintptr_t kDacCr = 0x00, kDacDhr12r1 = 0x08;
constexpr std::uint32_t kDacEn1 = 1u << 0;  // BOFF1 = 0: output buffer on

// ADC2 (13.13): one regular conversion of IN4 on TIM2 TRGO. 56-cycle
// sampling at 16 MHz (3.5 us) is ample for the DAC buffer's low output
// impedance; no DMA, EOCS 0, so there is no overrun: DR holds the latest.
constexpr std::uintptr_t kAdc2 = 0x40012100;
constexpr std::uintptr_t kAdcSr = 0x00, kAdcCr1 = 0x04, kAdcCr2 = 0x08, kAdcSmpr2 = 0x10,
                         kAdcSqr1 = 0x2C, kAdcSqr3 = 0x34, kAdcDr = 0x4C;
constexpr std::uint32_t kAdcEoc = 1u << 1;
constexpr std::uint32_t kAdcAdon = 1u << 0, kAdcSwstart = 1u << 30;
constexpr std::uint32_t kAdcExtselTim2Trgo = 6u << 24, kAdcExtenRising = 1u << 28;
constexpr unsigned kReadbackChannel = 4;
constexpr std::uint32_t kSample56Cycles = 3;
// A conversion is 68 ADC cycles = 544 core cycles; a poll costs >= 4.
constexpr int kEocPolls = 1000;

}  // namespace

void valve_safe() {
  reg(kGpiob + kBsrr) = 1u << (kValveEnablePin + 16);
  reg(kDac + kDacDhr12r1) = static_cast<std::uint32_t>(kValveDac.zero_code);
}

void valve_init() {
  // Safe state first: the valve enable is low before the pin becomes an
  // output, and the DAC holds the closed centre before it is enabled.
  valve_safe();
  gpio_mode(kGpiob, kValveEnablePin, kModeOutput);
  gpio_mode(kGpioa, kValveCommandPin, kModeAnalog);
  reg(kDac + kDacCr) = kDacEn1;
  reg(kAdc2 + kAdcCr1) = 0;  // 12 bit, no scan
  reg(kAdc2 + kAdcSmpr2) = kSample56Cycles << (3 * kReadbackChannel);
  reg(kAdc2 + kAdcSqr1) = 0;  // L = 0: one conversion
  reg(kAdc2 + kAdcSqr3) = kReadbackChannel;
  reg(kAdc2 + kAdcCr2) = kAdcAdon | kAdcExtselTim2Trgo | kAdcExtenRising;
}

void valve_readback_start() { reg(kAdc2 + kAdcCr2) = reg(kAdc2 + kAdcCr2) | kAdcSwstart; }

std::int32_t valve_readback_code(bool wait) {
  for (int i = 0; wait && i < kEocPolls && (reg(kAdc2 + kAdcSr) & kAdcEoc) == 0; ++i) {
  }
  return adc_to_dac_code(reg(kAdc2 + kAdcDr));
}

bool valve_enable_pin() { return (reg(kGpiob + kIdr) & (1u << kValveEnablePin)) != 0; }

}  // namespace aquaservo::hal::stm32f4

// Any fault or unexpected interrupt: valve disabled, DAC at its centre;
// the watchdog (if started) then resets the chip into the same state.
extern "C" void aquaservo_fault_stop() { aquaservo::hal::stm32f4::valve_safe(); }
