// Seeded Gaussian noise for the simulated sensors. The generator is
// explicit state: no hidden statics, the same seed gives the same noise.
#pragma once

#include <cstdint>

namespace aquaservo::plant_sim {

/// splitmix64 stream with Box-Muller normals. Host-only (uses libm).
class GaussianNoise {
 public:
  /// Starts the stream at seed; every run logs the seed it used.
  explicit GaussianNoise(std::uint64_t seed) : state_(seed) {}
  /// Next uniform in (0, 1), never 0 so log() is finite.
  double uniform();
  /// Next standard normal sample (mean 0, variance 1).
  double normal();

 private:
  std::uint64_t state_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace aquaservo::plant_sim
