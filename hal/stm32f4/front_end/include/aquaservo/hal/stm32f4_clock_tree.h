// The STM32F407 board's clock tree as numbers (RM0090 6.2, DS8626): the
// PLL settings the backend programs and every rate derived from them, at
// compile time, with the limits checked by static_assert. Pure; the
// register sequence that sets it up is in stm32f4_clock.cc.
//
// SYSCLK = HCLK = 128 MHz from the PLL: VCO input 2 MHz (HSE 8 MHz / 4, or
// HSI 16 MHz / 8), x 128 = 256 MHz, / 2. APB1 = APB2 = HCLK / 4 = 32 MHz
// (APB1 timers x 2 = 64 MHz). Why 128 MHz and not the part's 168: USART2
// sits on APB1 (at most 42 MHz), and 42 MHz cannot make 115200 Bd closer
// than 0.114 %; 32 MHz makes it within 0.08 %, and a 32 MHz APB2 gives
// SPI1 exactly the SSI clocks 1000/500/250/125 kHz by its power-of-two
// dividers, and the ADC 16 MHz. The step needs a few thousand cycles of
// the 128000 in a period.
//
// Source: AQUASERVO_STM32_CLOCK = hse (default: an 8 MHz crystal, the
// clock security system watching it) or hsi (no crystal: the internal
// 16 MHz RC, +-1 % at 25 C and several % over temperature - the sample
// period and the baud rate drift with it). Both give the same rates.
#pragma once

#include <cstdint>

namespace aquaservo::hal::stm32f4::clock {

/// True when the PLL runs from the HSE crystal (the hse build), false for HSI.
inline constexpr bool kFromHse = AQUASERVO_STM32_CLOCK_HSE != 0;
inline constexpr std::uint32_t kHseHz = 8000000;   ///< crystal on OSC_IN/OSC_OUT
inline constexpr std::uint32_t kHsiHz = 16000000;  ///< internal RC
/// PLLM: VCO input = source / M = 2 MHz (RM0090 recommends 2 MHz for jitter).
inline constexpr std::uint32_t kPllM = kFromHse ? 4 : 8;
inline constexpr std::uint32_t kPllN = 128;  ///< VCO = 256 MHz (100-432 MHz)
inline constexpr std::uint32_t kPllP = 2;    ///< SYSCLK = VCO / 2
inline constexpr std::uint32_t kPllQ = 6;    ///< 42.7 MHz on the 48 MHz domain (unused; <= 48 MHz)
inline constexpr std::uint32_t kVcoInHz = (kFromHse ? kHseHz : kHsiHz) / kPllM;
inline constexpr std::uint32_t kVcoHz = kVcoInHz * kPllN;
inline constexpr std::uint32_t kSysclkHz = kVcoHz / kPllP;
inline constexpr std::uint32_t kHclkHz = kSysclkHz;  ///< AHB prescaler 1: core, DWT
inline constexpr std::uint32_t kApb1Div = 4, kApb2Div = 4;
inline constexpr std::uint32_t kPclk1Hz = kHclkHz / kApb1Div;  ///< USART2, DAC, IWDG bus
inline constexpr std::uint32_t kPclk2Hz = kHclkHz / kApb2Div;  ///< SPI1, ADC
/// APB1 timer clock: doubled when the APB1 prescaler is not 1 (RM0090 6.2).
inline constexpr std::uint32_t kTim2Hz = kApb1Div == 1 ? kPclk1Hz : 2 * kPclk1Hz;
/// ADC clock = PCLK2 / 2 (ADCPRE 00).
inline constexpr std::uint32_t kAdcHz = kPclk2Hz / 2;
/// Flash wait states at 2.7-3.6 V: one per 30 MHz of HCLK (RM0090 table 10).
inline constexpr std::uint32_t kFlashLatency = (kHclkHz - 1) / 30000000u;

static_assert(kVcoInHz >= 1000000 && kVcoInHz <= 2000000, "PLL input 1-2 MHz");
static_assert(kVcoHz >= 100000000 && kVcoHz <= 432000000, "VCO 100-432 MHz");
static_assert(kSysclkHz <= 168000000 && kPclk1Hz <= 42000000 && kPclk2Hz <= 84000000,
              "bus clock limits (DS8626)");
static_assert(kVcoHz / kPllQ <= 48000000, "48 MHz domain limit");
static_assert(kAdcHz <= 36000000, "ADC clock limit at VDDA >= 2.4 V");
static_assert(kFlashLatency == 4, "128 MHz at 2.7-3.6 V needs 4 wait states");

/// |actual - nominal| <= nominal / 1000 (0.1 %), in integers.
constexpr bool within_0p1_percent(std::uint64_t actual_num, std::uint64_t actual_den, std::uint64_t nominal) {
  const std::uint64_t a = actual_num, b = actual_den * nominal;
  return (a > b ? a - b : b - a) * 1000 <= b;
}

/// TIM2: 1 MHz counts, 1000 counts per tick.
inline constexpr std::uint32_t kTim2CountHz = 1000000;
inline constexpr std::uint32_t kTim2Psc = kTim2Hz / kTim2CountHz - 1;
static_assert(within_0p1_percent(kTim2Hz, kTim2Psc + 1, kTim2CountHz), "tick timer within 0.1 %");

/// USART2 BRR for 115200 Bd, oversampling 16: PCLK1 / baud, rounded.
inline constexpr std::uint32_t kBaud = 115200;
inline constexpr std::uint32_t kUsartBrr = (kPclk1Hz + kBaud / 2) / kBaud;
static_assert(within_0p1_percent(kPclk1Hz, kUsartBrr, kBaud), "115200 Bd within 0.1 %");

}  // namespace aquaservo::hal::stm32f4::clock
