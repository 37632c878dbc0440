// The position front ends: SSI frame decoding (hal/ssi_frame.h), the
// analog path's oversampled scaling (stm32f4_scaling.h), and the
// simulator's transducer models, against hand-built frames, the board's
// component values and the loop's fault path.
#include <cmath>
#include <cstdint>

#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/hal/ssi_frame.h"
#include "aquaservo/hal/stm32f4_scaling.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/plant_sim/analog_transmitter.h"
#include "aquaservo/plant_sim/sensors.h"
#include "aquaservo/plant_sim/ssi_transducer.h"
#include "check.h"

using namespace aquaservo;

namespace {

// Gray to binary by the definition b_i = XOR of g_j for j >= i, bit by bit.
std::uint32_t gray_to_binary_slow(std::uint32_t g) {
  std::uint32_t b = 0, acc = 0;
  for (int i = 31; i >= 0; --i) {
    acc ^= (g >> i) & 1u;
    b |= acc << i;
  }
  return b;
}

void test_gray() {
  CHECK(hal::binary_to_gray(0b1001u) == 0b1101u);
  CHECK(hal::gray_to_binary(0b1101u) == 0b1001u);
  for (std::uint32_t b = 0; b < (1u << 20); b += 7) {
    const std::uint32_t g = hal::binary_to_gray(b);
    CHECK(hal::gray_to_binary(g) == b);
    CHECK(gray_to_binary_slow(g) == b);
    // Gray code: neighbours differ in exactly one bit.
    const std::uint32_t d = g ^ hal::binary_to_gray(b + 1);
    CHECK(d != 0 && (d & (d - 1)) == 0);
  }
  for (std::uint32_t g : {0xFFFFFFFFu, 0x80000000u, 0x00FFFFFFu, 0x12345678u})
    CHECK(hal::gray_to_binary(g) == gray_to_binary_slow(g));
}

// A 25-bit binary frame, laid out by hand: bit 31 latch, bits 30..7 the
// 24 position bits, bit 6 the error bit, bits 5..0 zero.
void test_ssi_frame_by_hand() {
  const hal::SsiFormat bin25{25, false};
  const std::uint32_t count = 305000;  // 0.28 m at 1 um with the 25 mm null zone
  const std::uint32_t word = 0x80000000u | (count << 7);
  CHECK(hal::ssi_word(count, false, bin25) == word);
  CHECK(hal::decode_ssi(word, bin25) == 305000);
  CHECK(hal::decode_ssi(word | (1u << 6), bin25) == hal::kInvalidPositionCode);  // error bit
  CHECK(hal::decode_ssi(word | 1u, bin25) == hal::kInvalidPositionCode);         // trailing bit
  CHECK(hal::decode_ssi(0xFFFFFFFFu, bin25) == hal::kInvalidPositionCode);       // data stuck high
  CHECK(hal::decode_ssi(word & 0x7FFFFFFFu, bin25) == 305000);  // the latch bit is not data
  // Gray: the same count in reflected code.
  const hal::SsiFormat gray25{25, true};
  const std::uint32_t gword = 0x80000000u | (hal::binary_to_gray(count) << 7);
  CHECK(hal::ssi_word(count, false, gray25) == gword);
  CHECK(hal::decode_ssi(gword, gray25) == 305000);
  // Read with the wrong code the count is wrong: the format must match the transducer.
  CHECK(hal::decode_ssi(gword, bin25) != 305000);
}

void test_ssi_formats() {
  for (int bits = 24; bits <= 26; ++bits)
    for (bool gray : {false, true}) {
      const hal::SsiFormat f{bits, gray};
      CHECK(hal::valid(f));
      for (std::uint32_t c : {0u, 1u, 25000u, 305000u, 525000u, hal::max_count(f)}) {
        CHECK(hal::decode_ssi(hal::ssi_word(c, false, f), f) == static_cast<std::int32_t>(c));
        CHECK(hal::decode_ssi(hal::ssi_word(c, true, f), f) == hal::kInvalidPositionCode);
      }
      CHECK(hal::max_count(f) == (1u << (bits - 1)) - 1u);
      // A frame one bit longer than configured spills its error bit into
      // the tail: rejected when that bit is set. (With it clear the count
      // reads halved: the frame length must match the transducer; see
      // docs/target.md.)
      const hal::SsiFormat longer{bits + 1, gray};
      if (bits < 26) {
        CHECK(hal::decode_ssi(hal::ssi_word(305000, true, longer), f) == hal::kInvalidPositionCode);
        if (!gray) CHECK(hal::decode_ssi(hal::ssi_word(305000, false, longer), f) == 152500);
      }
    }
  CHECK(!hal::valid(hal::SsiFormat{23, false}) && !hal::valid(hal::SsiFormat{27, true}));
}

// Scale: count 0 sits 25 mm before the stroke, so the valid counts at
// 1 um are 25000..525000 and a data line stuck low (count 0) is outside.
void test_ssi_scale() {
  const hal::AdcScale s1 = plant_sim::ssi_position_scale(1e-6);
  CHECK(s1.min_code == 25000 && s1.max_code == 525000);
  CHECK(!hal::code_valid(0, s1));
  CHECK(!hal::code_valid(hal::kInvalidPositionCode, s1));
  CHECK_NEAR(hal::counts_to_metres(305000, s1), 0.28, 3e-8);
  const hal::AdcScale s5 = plant_sim::ssi_position_scale(5e-6);
  CHECK(s5.min_code == 5000 && s5.max_code == 105000);
  CHECK_NEAR(hal::counts_to_metres(61000, s5), 0.28, 3e-8);
}

// The transducer model: nearest count inside; past the stroke but inside
// the measuring length a valid frame whose count the loop rejects; beyond
// the measuring length the error bit.
void test_ssi_transducer() {
  const hal::SsiFormat f{25, true};
  CHECK(hal::decode_ssi(plant_sim::ssi_transducer_word(0.28, 1e-6, f), f) == 305000);
  CHECK(hal::decode_ssi(plant_sim::ssi_transducer_word(0.2800004, 1e-6, f), f) == 305000);
  CHECK(hal::decode_ssi(plant_sim::ssi_transducer_word(0.2800006, 1e-6, f), f) == 305001);
  const std::int32_t past = hal::decode_ssi(plant_sim::ssi_transducer_word(0.51, 1e-6, f), f);
  CHECK(past == 535000);
  CHECK(!hal::code_valid(past, plant_sim::ssi_position_scale(1e-6)));
  CHECK(hal::decode_ssi(plant_sim::ssi_transducer_word(0.53, 1e-6, f), f) == hal::kInvalidPositionCode);
  CHECK(hal::decode_ssi(plant_sim::ssi_transducer_word(-0.03, 1e-6, f), f) == hal::kInvalidPositionCode);
}

// The board's analog path: 4/12/20 mA at 0/0.25/0.5 m, linear to the NE 43
// limits 3.8/20.5 mA (-6.25 mm, +15.6 mm) and the failure currents beyond.
void test_analog_transmitter() {
  CHECK_NEAR(plant_sim::transmitter_current_ma(0.0), 4.0, 1e-12);
  CHECK_NEAR(plant_sim::transmitter_current_ma(0.25), 12.0, 1e-12);
  CHECK_NEAR(plant_sim::transmitter_current_ma(0.5), 20.0, 1e-12);
  CHECK_NEAR(plant_sim::transmitter_current_ma(-0.005), 3.84, 1e-12);
  CHECK_NEAR(plant_sim::transmitter_current_ma(0.515), 20.48, 1e-12);
  CHECK(plant_sim::transmitter_current_ma(-0.007) == plant_sim::kFailureLowMa);
  CHECK(plant_sim::transmitter_current_ma(0.52) == plant_sim::kFailureHighMa);
  plant_sim::GaussianNoise n(1);
  const hal::AdcScale& a = hal::stm32f4::kPositionAdc;
  // 12 mA = 1.8 V = 2233.64 counts -> 2234 (test_stm32f4_scaling's hand value).
  CHECK(plant_sim::adc_conversion(12.0, 0.0, n) == 2234);
  CHECK(!hal::code_valid(plant_sim::adc_conversion(plant_sim::kFailureLowMa, 0.0, n), a));
  CHECK(!hal::code_valid(plant_sim::adc_conversion(plant_sim::kFailureHighMa, 0.0, n), a));
  CHECK(hal::code_valid(plant_sim::adc_conversion(3.84, 0.0, n), a));
  CHECK(hal::code_valid(plant_sim::adc_conversion(20.48, 0.0, n), a));
  CHECK(plant_sim::adc_conversion(40.0, 0.0, n) == 4095);  // the converter's rail
}

// Oversampling: the sum of n codes through oversampled() gives the same
// float bits as one code through the board's scaling (n is a power of
// two), and averaging n noisy conversions divides the noise by sqrt(n).
void test_oversampling() {
  namespace b = hal::stm32f4;
  for (int n : {1, 4, 16}) {
    CHECK(b::valid_oversampling(n));
    const hal::AdcScale s = b::oversampled(b::kPositionAdc, n);
    CHECK(s.min_code == 707 * n && s.max_code == 3815 * n);
    for (std::int32_t c = 700; c <= 3820; ++c)
      CHECK(hal::counts_to_metres(c * n, s) == hal::counts_to_metres(c, b::kPositionAdc));
    plant_sim::GaussianNoise noise(5);
    double s1 = 0.0, s2 = 0.0;
    const int m = 20000;
    for (int k = 0; k < m; ++k) {
      const double avg = plant_sim::oversampled_code(12.0, n, 2.0, noise) / static_cast<double>(n);
      s1 += avg;
      s2 += avg * avg;
    }
    const double mean = s1 / m, sd = std::sqrt(s2 / m - mean * mean);
    CHECK_NEAR(mean, 2233.64, 0.05);
    // 2 LSB rms per conversion; rounding adds 1/12 LSB^2 per conversion.
    CHECK_REL(sd, std::sqrt((4.0 + 1.0 / 12.0) / n), 0.03);
  }
  CHECK(!b::valid_oversampling(2) && !b::valid_oversampling(8) && !b::valid_oversampling(0));
}

// The loop's existing fault path: a piston past the stroke on the SSI
// transducer, and a broken 4-20 mA loop, fault the loop (valve off).
void test_fault_path() {
  for (auto sensor : {plant_sim::PositionSensor::kSsi, plant_sim::PositionSensor::kAnalog}) {
    plant_sim::ConverterOptions o;
    o.sensor = sensor;
    plant_sim::Plant plant(core::kNominalPlant, core::kControlPeriodS);
    plant.reset_at_rest(0.28);
    hal::HostSimBackend backend(plant, o);
    loop::ControlLoop<hal::HostSimBackend> control(backend);
    CHECK(control.configure(core::ControllerConfig{}) == core::ConfigError::kOk);
    control.tick();
    CHECK(control.fault() == loop::Fault::kNone);
    CHECK_NEAR(control.last_measurement().position_m, 0.28, sensor == plant_sim::PositionSensor::kSsi ? 1e-6 : 1e-4);
    backend.advance();
    plant.reset_at_rest(0.51);  // 10 mm past the end: a valid SSI frame, outside the stroke
    control.tick();
    if (sensor == plant_sim::PositionSensor::kSsi) {
      CHECK(control.fault() == loop::Fault::kPositionRange);
    } else {
      // 20.32 mA is inside NE 43's 20.5 mA: reported as 0.51 m, not clamped.
      CHECK(control.fault() == loop::Fault::kNone);
      CHECK_NEAR(control.last_measurement().position_m, 0.51, 1e-4);
      backend.advance();
      plant.reset_at_rest(0.53);  // beyond 20.5 mA: the transmitter signals failure
      control.tick();
      CHECK(control.fault() == loop::Fault::kPositionRange);
    }
    CHECK(backend.applied_volts() == 0.0);
  }
}

// SSI latency: at constant speed the reading lags by speed x latency.
void test_ssi_latency() {
  plant_sim::ConverterOptions o;
  o.sensor = plant_sim::PositionSensor::kSsi;
  o.ssi_latency_us = 500.0;
  plant_sim::SensorModel m(o);
  plant_sim::Plant plant(core::kNominalPlant, core::kControlPeriodS);
  plant.reset_at_rest(0.25);
  for (int k = 0; k < 300; ++k) {
    plant.advance(5.0);  // 0.05 m/s after the transient
    const auto s = m.sample(plant);
    if (k == 299) {
      const double lag = plant.position_m() - hal::counts_to_metres(s.position_code, m.scale());
      CHECK_NEAR(lag, 0.05 * 500e-6, 1.5e-6);  // 25 um, within a count and the float step
    }
  }
}

}  // namespace

int main() {
  test_gray();
  test_ssi_frame_by_hand();
  test_ssi_formats();
  test_ssi_scale();
  test_ssi_transducer();
  test_analog_transmitter();
  test_oversampling();
  test_fault_path();
  test_ssi_latency();
  return test::finish("test_position_sensors");
}
