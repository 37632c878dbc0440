// Build-time settings of the STM32F407 board's position front end, from
// the CMake cache (hal/CMakeLists.txt: AQUASERVO_STM32_POSITION_SENSOR,
// AQUASERVO_STM32_OVERSAMPLING, AQUASERVO_SSI_*), and the pure arithmetic
// the interrupt code uses: testable on the host, no register access.
#pragma once

#include <cstdint>

#include "aquaservo/hal/converters.h"
#include "aquaservo/hal/stm32f4_clock_tree.h"
#include "aquaservo/hal/ssi_frame.h"
#include "aquaservo/hal/stm32f4_scaling.h"

namespace aquaservo::hal::stm32f4 {

// ---- analog (4-20 mA) front end ----

/// ADC conversions per 1 ms tick, summed in the interrupt (1, 4 or 16).
inline constexpr int kOversampling = AQUASERVO_STM32_OVERSAMPLING;
static_assert(valid_oversampling(kOversampling), "AQUASERVO_STM32_OVERSAMPLING must be 1, 4 or 16");
/// The loop's scaling of the summed codes.
inline constexpr AdcScale kAnalogPositionAdc = oversampled(kPositionAdc, kOversampling);

/// Sum of n 12-bit conversions (the DMA buffer), as the position code;
/// pure, interrupt-safe, n additions.
constexpr std::int32_t sum_conversions(const volatile std::uint16_t* codes, int n) {
  std::int32_t sum = 0;
  for (int i = 0; i < n; ++i) sum += static_cast<std::int32_t>(codes[i] & 0xFFFu);
  return sum;
}

/// ADC clock 16 MHz (PCLK2 / 2, stm32f4_clock_tree.h), 56-cycle sampling +
/// 12 conversion cycles: 4.25 us per conversion, so n conversions take
/// n x 4.25 us after the TIM2 trigger (68 us at n = 16) before the tick runs.
inline constexpr std::uint32_t kAdcClockHz = clock::kAdcHz;
inline constexpr std::uint32_t kAdcCyclesPerConversion = 56 + 12;
/// Time from the TIM2 trigger to the end of the last conversion, ns.
inline constexpr std::uint32_t kAnalogAcquisitionNs =
    static_cast<std::uint32_t>(static_cast<std::uint64_t>(kOversampling) * kAdcCyclesPerConversion *
                               1000000000ull / kAdcClockHz);

// ---- SSI front end ----

/// Frame format of the transducer (AQUASERVO_SSI_FRAME_BITS, AQUASERVO_SSI_GRAY).
inline constexpr SsiFormat kSsiFormat{AQUASERVO_SSI_FRAME_BITS, AQUASERVO_SSI_GRAY != 0};
static_assert(valid(kSsiFormat), "AQUASERVO_SSI_FRAME_BITS must be 24..26");
/// Transducer resolution, metres per count (AQUASERVO_SSI_RESOLUTION_NM).
inline constexpr double kSsiMetresPerCount = AQUASERVO_SSI_RESOLUTION_NM * 1e-9;
static_assert(AQUASERVO_SSI_RESOLUTION_NM >= 1000 && AQUASERVO_SSI_RESOLUTION_NM <= 5000,
              "AQUASERVO_SSI_RESOLUTION_NM must be 1000..5000 (1-5 um)");
/// Distance from the transducer's count 0 to the stroke's start (its null
/// zone as mounted), metres: count 0, a data line stuck low, is then
/// outside the stroke.
inline constexpr double kSsiZeroOffsetM = 0.025;
/// The loop's scaling of the decoded counts: valid codes are the stroke.
inline constexpr AdcScale kSsiPositionAdc = ssi_scale(kSsiMetresPerCount, kSsiZeroOffsetM, 0.0, 0.5);

/// SPI1 clock: APB2 (32 MHz) divided by 2^(BR + 1); AQUASERVO_SSI_CLOCK_KHZ
/// must be one of 1000, 500, 250, 125 (cable length: 1 MHz up to about
/// 25 m, 125 kHz up to about 300 m, per the usual SSI tables).
inline constexpr std::uint32_t kSsiClockHz = AQUASERVO_SSI_CLOCK_KHZ * 1000u;
/// SPI CR1 BR field for a clock of hz from apb_hz exactly, or -1 if none.
constexpr int spi_baud_field(std::uint32_t apb_hz, std::uint32_t hz) {
  for (int br = 0; br < 8; ++br)
    if (apb_hz / (2u << br) == hz && apb_hz % (2u << br) == 0) return br;
  return -1;
}
inline constexpr int kSsiBaudField = spi_baud_field(clock::kPclk2Hz, kSsiClockHz);
static_assert(kSsiBaudField >= 4 && kSsiBaudField <= 7,
              "AQUASERVO_SSI_CLOCK_KHZ must be 1000, 500, 250 or 125");
/// Duration of one 32-clock frame read, ns (64 us at 500 kHz).
inline constexpr std::uint32_t kSsiFrameNs = 32u * (1000000000u / kSsiClockHz);

/// Combines the two 16-bit SPI words (first received = high half) and
/// decodes the frame: the position count, or kInvalidPositionCode for a
/// set error bit or a frame that does not decode. Pure, interrupt-safe.
constexpr std::int32_t decode_spi_words(std::uint16_t first, std::uint16_t second) {
  const std::uint32_t word = (static_cast<std::uint32_t>(first) << 16) | second;
  return decode_ssi(word, kSsiFormat);
}

}  // namespace aquaservo::hal::stm32f4
