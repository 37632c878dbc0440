#include "aquaservo/plant_sim/sensors.h"

#include <cmath>

#include "aquaservo/core/config.h"

namespace aquaservo::plant_sim {

hal::AdcScale adc_scale_for(const ConverterOptions& o) {
  if (o.adc_bits == 0) return hal::kIdealAdc;
  const std::int32_t full = (std::int32_t{1} << o.adc_bits) - 1;
  const float span_m = core::ConfigLimits::kMaxPositionM - core::ConfigLimits::kMinPositionM;
  return {span_m / static_cast<float>(full), core::ConfigLimits::kMinPositionM, 0, full};
}

hal::DacScale dac_scale_for(const ConverterOptions& o) {
  if (o.dac_bits == 0) return hal::kIdealDac;
  const std::int32_t full = (std::int32_t{1} << o.dac_bits) - 1;
  const std::int32_t mid = std::int32_t{1} << (o.dac_bits - 1);
  const float counts_per_volt = static_cast<float>(full) / 20.0f;
  return {counts_per_volt, mid, 0, full};
}

double design_resolution_m(const ConverterOptions& o) {
  const double q = static_cast<double>(adc_scale_for(o).metres_per_count);
  return q > kFloatPositionStepM ? q : kFloatPositionStepM;
}

double design_noise_std_m(const ConverterOptions& o) { return o.noise_std_m; }

hal::SensorSample SensorModel::sample(const Plant& plant) {
  double y_m = plant.position_m();
  if (noise_std_m_ > 0.0) y_m += noise_std_m_ * noise_.normal();
  const double code =
      std::nearbyint((y_m - static_cast<double>(scale_.offset_m)) /
                     static_cast<double>(scale_.metres_per_count));
  const double lo = min_code_, hi = max_code_;
  const double clamped = code < lo ? lo : (code > hi ? hi : code);
  const auto& x = plant.state();
  return {static_cast<std::int32_t>(clamped), static_cast<float>(x(1, 0)),
          static_cast<float>(x(2, 0)), true};
}

}  // namespace aquaservo::plant_sim
