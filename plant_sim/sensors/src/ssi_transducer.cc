#include "aquaservo/plant_sim/ssi_transducer.h"

#include <cmath>

#include "aquaservo/core/config.h"

namespace aquaservo::plant_sim {

hal::AdcScale ssi_position_scale(double metres_per_count) {
  using L = core::ConfigLimits;
  return hal::ssi_scale(metres_per_count, kSsiZeroOffsetM, L::kMinPositionM, L::kMaxPositionM);
}

std::uint32_t ssi_transducer_word(double y_m, double metres_per_count, const hal::SsiFormat& f) {
  using L = core::ConfigLimits;
  const bool lost = y_m < L::kMinPositionM - kSsiZeroOffsetM ||
                    y_m > L::kMaxPositionM + kSsiOverTravelM;
  if (lost) return hal::ssi_word(0, true, f);
  const double count = std::nearbyint((y_m + kSsiZeroOffsetM) / metres_per_count);
  return hal::ssi_word(static_cast<std::uint32_t>(count), false, f);
}

}  // namespace aquaservo::plant_sim
