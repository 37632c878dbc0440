#include "aquaservo/plant_sim/analog_transmitter.h"

#include <cmath>

#include "aquaservo/hal/stm32f4_scaling.h"

namespace aquaservo::plant_sim {

double transmitter_current_ma(double y_m) {
  namespace b = hal::stm32f4;
  const double i = 4.0 + 16.0 * y_m / static_cast<double>(b::kStrokeM);
  if (i < kTransmitterMinMa) return kFailureLowMa;
  if (i > kTransmitterMaxMa) return kFailureHighMa;
  return i;
}

std::int32_t adc_conversion(double i_ma, double noise_lsb, GaussianNoise& noise) {
  namespace b = hal::stm32f4;
  double code = i_ma * 1e-3 * static_cast<double>(b::kShuntOhm) / static_cast<double>(b::kVrefV) *
                static_cast<double>(b::kAdcFullScale);
  if (noise_lsb > 0.0) code += noise_lsb * noise.normal();
  code = std::nearbyint(code);
  if (code < 0.0) code = 0.0;
  if (code > b::kAdcFullScale) code = b::kAdcFullScale;
  return static_cast<std::int32_t>(code);
}

std::int32_t oversampled_code(double i_ma, int n, double noise_lsb, GaussianNoise& noise) {
  std::int32_t sum = 0;
  for (int k = 0; k < n; ++k) sum += adc_conversion(i_ma, noise_lsb, noise);
  return sum;
}

}  // namespace aquaservo::plant_sim
