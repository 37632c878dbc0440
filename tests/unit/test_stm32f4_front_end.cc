// The STM32F4 position front ends' build-time settings and the pure
// arithmetic their interrupts run (stm32f4_front_end_settings.h), host
// compiled with the same CMake settings the board image uses.
#include <cstdint>

#include "aquaservo/hal/stm32f4_front_end_settings.h"
#include "aquaservo/plant_sim/sensors.h"
#include "aquaservo/plant_sim/ssi_transducer.h"
#include "check.h"

using namespace aquaservo;
namespace b = hal::stm32f4;

int main() {
  // Analog: the DMA buffer's sum with the oversampled scaling gives the
  // bits of one code through the board's scaling; the simulator's analog
  // sensor at the board's n uses the same scaling.
  const std::uint16_t buf[16] = {2234, 2234, 2235, 2233, 2234, 2234, 2234, 2234,
                                 2234, 2234, 2234, 2234, 2234, 2234, 2234, 0xF000 | 2234};
  CHECK(b::sum_conversions(buf, 16) == 16 * 2234);  // bits above 12 are masked
  CHECK(b::sum_conversions(buf, 1) == 2234);
  CHECK(b::kAnalogPositionAdc == b::oversampled(b::kPositionAdc, b::kOversampling));
  plant_sim::ConverterOptions analog;
  analog.sensor = plant_sim::PositionSensor::kAnalog;
  analog.oversampling = b::kOversampling;
  CHECK(plant_sim::adc_scale_for(analog) == b::kAnalogPositionAdc);
  // 16 conversions of 68 ADC cycles at 8 MHz: 136 us from trigger to tick.
  CHECK(b::kAnalogAcquisitionNs == static_cast<std::uint32_t>(b::kOversampling) * 4250u);  // 68 cycles at 16 MHz

  // SSI: SPI prescaler fields (APB2 16 MHz / 2^(BR+1)), the default 500 kHz.
  CHECK(b::spi_baud_field(16000000u, 1000000u) == 3);
  CHECK(b::spi_baud_field(16000000u, 500000u) == 4);
  CHECK(b::spi_baud_field(16000000u, 250000u) == 5);
  CHECK(b::spi_baud_field(16000000u, 125000u) == 6);
  CHECK(b::spi_baud_field(16000000u, 300000u) == -1);
  CHECK(b::kSsiFrameNs == 32ull * 1000000000ull / b::kSsiClockHz);  // 64 us at 500 kHz
  // The two SPI words of a frame decode to the transducer's count; the
  // board and the simulator use one scaling.
  const std::uint32_t count = 305000;
  const std::uint32_t w = hal::ssi_word(count, false, b::kSsiFormat);
  CHECK(b::decode_spi_words(static_cast<std::uint16_t>(w >> 16), static_cast<std::uint16_t>(w)) ==
        static_cast<std::int32_t>(count));
  const std::uint32_t e = hal::ssi_word(count, true, b::kSsiFormat);
  CHECK(b::decode_spi_words(static_cast<std::uint16_t>(e >> 16), static_cast<std::uint16_t>(e)) ==
        hal::kInvalidPositionCode);
  CHECK(b::decode_spi_words(0xFFFF, 0xFFFF) == hal::kInvalidPositionCode);  // open cable
  CHECK(!hal::code_valid(b::decode_spi_words(0, 0), b::kSsiPositionAdc));  // data stuck low
  CHECK(b::kSsiPositionAdc == plant_sim::ssi_position_scale(b::kSsiMetresPerCount));
  CHECK_NEAR(hal::counts_to_metres(static_cast<std::int32_t>(count), b::kSsiPositionAdc),
             static_cast<double>(count) * b::kSsiMetresPerCount - b::kSsiZeroOffsetM, 3e-8);
  return test::finish("test_stm32f4_front_end");
}
