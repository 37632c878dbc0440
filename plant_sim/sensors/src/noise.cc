#include "aquaservo/plant_sim/noise.h"

#include <cmath>

namespace aquaservo::plant_sim {

double GaussianNoise::uniform() {
  state_ += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  // 53 random bits, offset by half an ulp so the result is never 0.
  return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
}

double GaussianNoise::normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  const double theta = 6.283185307179586 * uniform();
  spare_ = r * std::sin(theta);
  have_spare_ = true;
  return r * std::cos(theta);
}

}  // namespace aquaservo::plant_sim
