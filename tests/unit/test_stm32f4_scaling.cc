// The STM32F407 board's converter scalings (hal/stm32f4/front_end/.../stm32f4_scaling.h)
// against the front end's component values, worked by hand:
// 4 mA x 150 ohm = 0.6 V = 0.6 / 3.3 x 4095 = 744.55 counts; 20 mA = 3.0 V =
// 3722.73 counts; 0.5 m over 2978.18 counts = 1.6789e-4 m/count. DAC with
// its buffer on: 0.2 V = code 248, 3.1 V = code 3847.
#include "aquaservo/hal/converters.h"
#include "aquaservo/hal/stm32f4_scaling.h"
#include "check.h"

int main() {
  using namespace aquaservo::hal;
  const AdcScale& a = stm32f4::kPositionAdc;
  CHECK_NEAR(stm32f4::kCodeAt4mA, 744.545, 1e-3);
  CHECK_NEAR(stm32f4::kCodeAt20mA, 3722.727, 1e-3);
  CHECK_REL(a.metres_per_count, 0.5 / 2978.182, 1e-6);
  // Ends of the stroke and mid-stroke (12 mA = 1.8 V = 2233.64 counts).
  CHECK_NEAR(counts_to_metres(745, a), 0.0, 1e-4);
  CHECK_NEAR(counts_to_metres(3723, a), 0.5, 1e-4);
  CHECK_NEAR(counts_to_metres(2234, a), 0.25, 1e-4);
  // Live zero: a broken loop (0 mA, code 0) and a short to the rail (code
  // 4095) are out of range; 3.8 mA (707.3) and 20.5 mA (3815.9) bound the band.
  CHECK(!code_valid(0, a));
  CHECK(!code_valid(4095, a));
  CHECK(a.min_code == 707 && a.max_code == 3815);
  CHECK(code_valid(745, a) && code_valid(3723, a));

  const DacScale& d = stm32f4::kValveDac;
  CHECK(d.min_code == 248 && d.max_code == 3847 && d.zero_code == 2048);
  CHECK_NEAR(d.counts_per_volt, 179.95, 1e-4);
  CHECK(volts_to_counts(0.0f, d) == 2048);
  CHECK(volts_to_counts(-10.0f, d) == 248);
  CHECK(volts_to_counts(10.0f, d) == 3847);  // 2048 + 1800 clamps to the 3.1 V code
  CHECK(volts_to_counts(1.0f, d) == 2228);   // 2048 + 179.95 rounded
  CHECK_NEAR(3847.0 / 4095.0 * 3.3, 3.1, 1e-3);  // the DAC stays 0.2 V inside its rails
  return aquaservo::test::finish("test_stm32f4_scaling");
}
