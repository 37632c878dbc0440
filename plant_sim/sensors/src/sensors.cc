#include "aquaservo/plant_sim/sensors.h"

#include <cmath>

#include "aquaservo/hal/ssi_frame.h"
#include "aquaservo/hal/stm32f4_scaling.h"
#include "aquaservo/plant_sim/analog_transmitter.h"
#include "aquaservo/plant_sim/ssi_transducer.h"

namespace aquaservo::plant_sim {

hal::AdcScale adc_scale_for(const ConverterOptions& o) {
  if (o.sensor == PositionSensor::kAnalog)
    return hal::stm32f4::oversampled(hal::stm32f4::kPositionAdc, o.oversampling);
  if (o.sensor == PositionSensor::kSsi)
    return ssi_position_scale(o.ssi_resolution_m, o.stroke_min_m, o.stroke_max_m);
  // The span in float as the compiled-in limits give it: 0.5f - 0.0f for
  // the default stroke, so its scales are bit-identical to kIdealAdc and
  // to the N-bit converter over 0..0.5 m.
  const float span_m = static_cast<float>(o.stroke_max_m) - static_cast<float>(o.stroke_min_m);
  const float offset_m = static_cast<float>(o.stroke_min_m);
  if (o.adc_bits == 0) return {span_m / 1073741824.0f, offset_m, 0, 1073741824};
  const std::int32_t full = (std::int32_t{1} << o.adc_bits) - 1;
  return {span_m / static_cast<float>(full), offset_m, 0, full};
}

hal::DacScale dac_scale_for(const ConverterOptions& o) {
  if (o.dac_bits == 0) return hal::kIdealDac;
  const std::int32_t full = (std::int32_t{1} << o.dac_bits) - 1;
  const std::int32_t mid = std::int32_t{1} << (o.dac_bits - 1);
  const float counts_per_volt = static_cast<float>(full) / 20.0f;
  return {counts_per_volt, mid, 0, full};
}

double design_resolution_m(const ConverterOptions& o) {
  // Analog: one conversion's step, not the sum's. Without converter noise
  // the n conversions agree and the average is no finer than one; with
  // it, the noise term below carries what averaging gains. Conservative.
  const double q = o.sensor == PositionSensor::kAnalog
                       ? static_cast<double>(hal::stm32f4::kPositionAdc.metres_per_count)
                       : static_cast<double>(adc_scale_for(o).metres_per_count);
  const double f = float_position_step_m(o.stroke_min_m, o.stroke_max_m);
  return q > f ? q : f;
}

double design_noise_std_m(const ConverterOptions& o) {
  if (o.sensor != PositionSensor::kAnalog) return o.noise_std_m;
  const double lsb = static_cast<double>(hal::stm32f4::kPositionAdc.metres_per_count);
  const double adc = o.adc_noise_lsb * lsb / std::sqrt(static_cast<double>(o.oversampling));
  return std::sqrt(o.noise_std_m * o.noise_std_m + adc * adc);
}

std::int32_t SensorModel::position_code(double y_m) {
  switch (options_.sensor) {
    case PositionSensor::kAnalog:
      return oversampled_code(transmitter_current_ma(y_m), options_.oversampling,
                              options_.adc_noise_lsb, noise_);
    case PositionSensor::kSsi: {
      // The transducer sampled latency earlier: linear interpolation
      // between this tick's and the previous tick's position.
      const double f = options_.ssi_latency_us * 1e-6 / core::kControlPeriodS;
      const double prev = have_previous_ ? previous_y_m_ : y_m;
      previous_y_m_ = y_m;
      have_previous_ = true;
      const double seen = y_m - f * (y_m - prev);
      const hal::SsiFormat fmt{options_.ssi_frame_bits, options_.ssi_gray};
      return hal::decode_ssi(
          ssi_transducer_word(seen, options_.ssi_resolution_m, fmt, options_.stroke_min_m, options_.stroke_max_m),
          fmt);
    }
    case PositionSensor::kIdeal: break;
  }
  const double code = std::nearbyint((y_m - static_cast<double>(scale_.offset_m)) /
                                     static_cast<double>(scale_.metres_per_count));
  const double lo = min_code_, hi = max_code_;
  return static_cast<std::int32_t>(code < lo ? lo : (code > hi ? hi : code));
}

hal::SensorSample SensorModel::sample(const PlantModel& plant) {
  double y_m = plant.position_m();
  if (noise_std_m_ > 0.0) y_m += noise_std_m_ * noise_.normal();
  const auto& x = plant.state();
  return {position_code(y_m), static_cast<float>(x(1, 0)), static_cast<float>(x(2, 0)), true};
}

}  // namespace aquaservo::plant_sim
