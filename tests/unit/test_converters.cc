// Converter scalings at the HAL boundary and configuration validation.
#include <cmath>
#include <cstdint>

#include "aquaservo/core/config.h"
#include "aquaservo/core/model.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/plant_sim/sensors.h"
#include "check.h"

using namespace aquaservo;

namespace {

void test_dac_12bit() {
  plant_sim::ConverterOptions o;
  o.dac_bits = 12;
  const hal::DacScale s = plant_sim::dac_scale_for(o);
  CHECK(hal::volts_to_counts(0.0f, s) == 2048);
  CHECK(hal::volts_to_counts(10.0f, s) == 4095);
  CHECK(hal::volts_to_counts(-10.0f, s) == 0);
  CHECK(hal::volts_to_counts(20.0f, s) == 4095);  // clamped, never wraps
  // One count is 20 V / 4095 = 4.884 mV.
  CHECK(hal::volts_to_counts(0.0049f, s) == 2049);
  CHECK(hal::volts_to_counts(-0.0049f, s) == 2047);
  CHECK_NEAR(hal::counts_to_volts(2049, s), 20.0 / 4095.0, 1e-9);
}

// A code a target reports may be any int32: the difference to the zero
// code is exact in 64 bits (INT32_MIN - 2048 overflowed int32 before).
void test_counts_to_volts_extreme_codes() {
  const hal::DacScale stm32{179.95f, 2048, 248, 3847};
  CHECK(hal::counts_to_volts(INT32_MIN, stm32) ==
        (-2147483648.0 - 2048.0) / static_cast<double>(179.95f));
  CHECK(hal::counts_to_volts(INT32_MAX, hal::kIdealDac) ==
        2147483647.0 / static_cast<double>(hal::kIdealDac.counts_per_volt));
  const hal::DacScale negative_zero{1.0f, -5, -10, 10};
  CHECK(hal::counts_to_volts(INT32_MAX, negative_zero) == 2147483652.0);
}

void test_rounding_half_away_from_zero() {
  const hal::DacScale unit{1.0f, 0, -100, 100};
  CHECK(hal::volts_to_counts(0.5f, unit) == 1);
  CHECK(hal::volts_to_counts(-0.5f, unit) == -1);
  CHECK(hal::volts_to_counts(0.49f, unit) == 0);
}

void test_ideal_converters() {
  // Ideal DAC: 9.3e-9 V per count; the float product volts * counts_per_volt
  // keeps 24 bits, so a command round-trips to float precision (2^-23 relative).
  CHECK(hal::volts_to_counts(10.0f, hal::kIdealDac) == 1073741824);
  CHECK(hal::volts_to_counts(-10.0f, hal::kIdealDac) == -1073741824);
  CHECK_NEAR(hal::counts_to_volts(hal::volts_to_counts(1.2345f, hal::kIdealDac), hal::kIdealDac),
             static_cast<double>(1.2345f), 1.2345 * 0x1p-23);
  // Ideal ADC: the code of 0.28 m maps back to 0.28 m within a float ulp.
  const std::int32_t code = static_cast<std::int32_t>(std::llround(0.28 / (0.5 / 1073741824.0)));
  CHECK(hal::code_valid(code, hal::kIdealAdc));
  CHECK_NEAR(hal::counts_to_metres(code, hal::kIdealAdc), 0.28, 3e-8);
  CHECK(!hal::code_valid(-1, hal::kIdealAdc));
  CHECK(!hal::code_valid(1073741825, hal::kIdealAdc));
}

void test_adc_quantisation() {
  plant_sim::ConverterOptions o;
  o.adc_bits = 12;
  const hal::AdcScale s = plant_sim::adc_scale_for(o);
  CHECK(s.max_code == 4095);
  CHECK_NEAR(hal::counts_to_metres(4095, s), 0.5, 1e-7);
  CHECK_NEAR(s.metres_per_count, 0.5 / 4095.0, 1e-10);
}

// run_pil() accepts a board only when its reported scalings equal the
// simulated ones, so equality must see every field.
void test_scale_equality() {
  static_assert(hal::kIdealAdc == hal::AdcScale{0.5f / 1073741824.0f, 0.0f, 0, 1073741824});
  static_assert(!(hal::kIdealDac == hal::DacScale{1073741824.0f / 10.0f, 0, -1073741824, 1}));
  plant_sim::ConverterOptions o;
  CHECK(plant_sim::adc_scale_for(o) == hal::kIdealAdc);
  o.adc_bits = 12;
  o.dac_bits = 12;
  const hal::AdcScale a = plant_sim::adc_scale_for(o);
  const hal::DacScale d = plant_sim::dac_scale_for(o);
  CHECK(!(a == hal::kIdealAdc));
  CHECK(!(d == hal::kIdealDac));
  hal::AdcScale a2 = a;
  CHECK(a2 == a);
  a2.offset_m = 0.001f;
  CHECK(!(a2 == a));
  a2 = a;
  a2.min_code = 1;
  CHECK(!(a2 == a));
  hal::DacScale d2 = d;
  d2.zero_code += 1;
  CHECK(!(d2 == d));
  d2 = d;
  d2.counts_per_volt *= 2.0f;
  CHECK(!(d2 == d));
}

// PIL against a board with its own ADC samples through
// SensorModel(o, board_adc): nearest code of the board's scaling, not
// clamped, and the same seeded noise draws as SensorModel(o), so a run is
// bit-identical to SIL whenever the scalings agree.
void test_board_sensor_model() {
  plant_sim::Plant plant(core::kNominalPlant, core::kControlPeriodS);
  plant.reset_at_rest(0.28);
  plant_sim::ConverterOptions o;
  // 1e-4 m per count over codes 0..1000 (0..0.1 m): 0.28 m is code 2800.
  const hal::AdcScale small{1e-4f, 0.0f, 0, 1000};
  const hal::SensorSample board = plant_sim::SensorModel(o, small).sample(plant);
  CHECK(board.position_code == static_cast<std::int32_t>(std::nearbyint(
                                   0.28 / static_cast<double>(1e-4f))));
  CHECK(board.position_code > small.max_code);
  o.adc_bits = 12;  // 0.28 m is code 2293 of 4095: inside the range, so no clamp either way
  o.noise_std_m = 1e-3;  // about 8 counts
  o.seed = 7;
  plant_sim::SensorModel sim(o);
  plant_sim::SensorModel same(o, plant_sim::adc_scale_for(o));
  bool varied = false;
  std::int32_t first = 0;
  for (int k = 0; k < 50; ++k) {
    const std::int32_t a = sim.sample(plant).position_code;
    CHECK(a == same.sample(plant).position_code);
    if (k == 0) first = a;
    varied = varied || a != first;
  }
  CHECK(varied);  // the noise is on, so equal codes mean equal draws
}

void test_config_validation() {
  using E = core::ConfigError;
  core::ControllerConfig c;
  CHECK(core::validate(c) == E::kOk);
  auto with = [](auto change) {
    core::ControllerConfig x;
    change(x);
    return core::validate(x);
  };
  CHECK(with([](auto& x) { x.kp_v_per_m = std::nanf(""); }) == E::kKp);
  CHECK(with([](auto& x) { x.kp_v_per_m = 0.0f; }) == E::kKp);
  CHECK(with([](auto& x) { x.kp_v_per_m = 40000.0f; }) == E::kKp);
  CHECK(with([](auto& x) { x.pf_rad_s = 5000.0f; }) == E::kPf);
  CHECK(with([](auto& x) { x.pf_rad_s = INFINITY; }) == E::kPf);
  CHECK(with([](auto& x) { x.setpoint_m = -0.01f; }) == E::kSetpoint);
  CHECK(with([](auto& x) { x.observer_x0_m = 7.0f; }) == E::kOk);  // ignored unless given
  CHECK(with([](auto& x) { x.observer_x0_given = true; x.observer_x0_m = 7.0f; }) == E::kObserverX0);
  CHECK(with([](auto& x) { x.estimator = static_cast<core::Estimator>(3); }) == E::kEstimator);
  CHECK(with([](auto& x) { x.design = static_cast<core::Design>(2); }) == E::kDesign);
}

}  // namespace

int main() {
  test_dac_12bit();
  test_counts_to_volts_extreme_codes();
  test_rounding_half_away_from_zero();
  test_ideal_converters();
  test_adc_quantisation();
  test_scale_equality();
  test_board_sensor_model();
  test_config_validation();
  return test::finish("test_converters");
}
