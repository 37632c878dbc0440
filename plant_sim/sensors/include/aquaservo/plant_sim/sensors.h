// The converters between the simulated plant and the firmware: position
// ADC (optional quantisation and seeded Gaussian noise), rate sensors for
// section 4, and the valve DAC. Shared by the in-process backend and the
// processor-in-the-loop harness so both feed the firmware the same codes.
#pragma once

#include <cstdint>

#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/plant_sim/noise.h"
#include "aquaservo/plant_sim/plant.h"

namespace aquaservo::plant_sim {

/// Which position transducer and front end a run reads.
enum class PositionSensor : std::uint8_t {
  kIdeal,   ///< the converter of adc_bits (default: 30-bit, finer than float)
  kAnalog,  ///< 4-20 mA transmitter into the STM32F4 board's 12-bit ADC, oversampled
  kSsi,     ///< magnetostrictive transducer with an SSI interface
};

/// Converter options of a host run. The defaults are ideal: no
/// quantisation beyond float resolution and no noise.
struct ConverterOptions {
  int adc_bits = 0;          ///< ideal sensor: 0 (30-bit) or 8..24 bits over the stroke
  int dac_bits = 0;          ///< 0: ideal (31-bit bipolar); else 8..24 bits over +/-10 V
  double noise_std_m = 0.0;  ///< position sensor noise, standard deviation in metres
  std::uint64_t seed = 1;    ///< noise seed (logged by the caller)
  PositionSensor sensor = PositionSensor::kIdeal;  ///< transducer and front end
  int oversampling = 16;     ///< analog: conversions summed per tick, 1, 4 or 16
  double adc_noise_lsb = 0.0;  ///< analog: converter noise per conversion, LSB rms (0..8)
  int ssi_frame_bits = 25;   ///< ssi: frame length, 24..26 (position bits + error bit)
  bool ssi_gray = true;      ///< ssi: Gray (true) or binary position code
  double ssi_resolution_m = 1e-6;  ///< ssi: metres per count, 1e-6..5e-6
  double ssi_latency_us = 0.0;     ///< ssi: transducer's sampling latency, 0..1000 us
  /// The stroke the ideal, quantised and SSI sensors span, metres (the
  /// parameter set's stroke.min_m..stroke.max_m; default the compiled-in
  /// 0..0.5 m, whose scales are exactly hal::kIdealAdc and the board's).
  double stroke_min_m = 0.0;
  double stroke_max_m = 0.5;  ///< see stroke_min_m
};

/// ADC scaling for the options: ideal (2^30 counts) or an N-bit unipolar
/// converter over the options' stroke, the SSI transducer over it, or the
/// board's analog front end (its own 0..0.5 m).
hal::AdcScale adc_scale_for(const ConverterOptions& o);

/// DAC scaling for the options: ideal or an N-bit unipolar converter whose
/// mid-code is 0 V and whose span is +/-10 V.
hal::DacScale dac_scale_for(const ConverterOptions& o);

/// Float resolution of a position in the default stroke's upper half
/// [0.25, 0.5) m: 2^-25 m, the finest step the firmware's float position
/// can take there. The ideal converter is finer, so this is the ideal
/// sensor's resolution on the default stroke (float_position_step_m()).
inline constexpr double kFloatPositionStepM = 1.0 / 33554432.0;

/// The float step of a position anywhere in [stroke_min_m, stroke_max_m]:
/// 2^-24 x the smallest power of two >= the largest |end| (a float has 24
/// significant bits). kFloatPositionStepM for the default 0..0.5 m; 2^-24 m
/// for a 1 m stroke (lift_125_oil), whose upper half [0.5, 1) m has twice
/// the default's step.
constexpr double float_position_step_m(double stroke_min_m, double stroke_max_m) {
  const double a = stroke_min_m < 0.0 ? -stroke_min_m : stroke_min_m;
  const double b = stroke_max_m < 0.0 ? -stroke_max_m : stroke_max_m;
  const double m = a > b ? a : b;
  double p = 1.0;
  while (p < m) p *= 2.0;
  while (p / 2.0 >= m && p > 1e-30) p /= 2.0;
  return p / 16777216.0;
}
static_assert(float_position_step_m(0.0, 0.5) == kFloatPositionStepM);
static_assert(float_position_step_m(0.0, 1.0) == 2.0 * kFloatPositionStepM);

/// Resolution q the Kalman design assumes for the options' position
/// reading: the converter step, at least the float step over the options'
/// stroke (float_position_step_m()).
double design_resolution_m(const ConverterOptions& o);

/// Standard deviation sigma the Kalman design assumes: the position noise
/// of the options, plus for the analog path the converter noise after
/// averaging (adc_noise_lsb / sqrt(oversampling) LSB).
double design_noise_std_m(const ConverterOptions& o);

/// Samples a plant the way the board's sensors would.
class SensorModel {
 public:
  /// The converter the options describe: codes clamped to its range the
  /// way a real ADC saturates.
  explicit SensorModel(const ConverterOptions& o)
      : options_(o), scale_(adc_scale_for(o)), min_code_(scale_.min_code), max_code_(scale_.max_code),
        noise_std_m_(o.noise_std_m), noise_(o.seed) {}

  /// A board's own converter, as it reports it (PIL on --serial with
  /// --adc-bits/--dac-bits left at 0): o gives the noise and its seed,
  /// board_adc the codes. Not clamped to the board's range: an out-of-range
  /// code is the board's to reject, so it must see one.
  SensorModel(const ConverterOptions& o, const hal::AdcScale& board_adc)
      : options_(o), scale_(board_adc), min_code_(INT32_MIN), max_code_(INT32_MAX),
        noise_std_m_(o.noise_std_m), noise_(o.seed) {
    options_.sensor = PositionSensor::kIdeal;  // nearest code of the board's linear scaling
  }

  /// Converts the plant's position (plus noise, one draw per call when
  /// noise_std_m > 0) to the nearest ADC code, clamped as the constructor
  /// says, and passes true velocity and acceleration as the rate sensors.
  hal::SensorSample sample(const PlantModel& plant);

  /// The scaling the firmware must apply to the codes.
  const hal::AdcScale& scale() const { return scale_; }

 private:
  // The code of position y_m as the configured transducer reports it.
  std::int32_t position_code(double y_m);

  ConverterOptions options_;
  hal::AdcScale scale_;
  double previous_y_m_ = 0.0;  // ssi latency: the position one tick ago
  bool have_previous_ = false;
  std::int32_t min_code_;  // clamp range of the codes sample() returns
  std::int32_t max_code_;
  double noise_std_m_;
  GaussianNoise noise_;
};

}  // namespace aquaservo::plant_sim
