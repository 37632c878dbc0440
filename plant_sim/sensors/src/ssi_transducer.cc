#include "aquaservo/plant_sim/ssi_transducer.h"

#include <cmath>


namespace aquaservo::plant_sim {

hal::AdcScale ssi_position_scale(double metres_per_count, double stroke_min_m, double stroke_max_m) {
  // Count 0 lies kSsiZeroOffsetM before the stroke's start: an offset of
  // stroke_min - kSsiZeroOffsetM (for the default stroke exactly the board's).
  return hal::ssi_scale(metres_per_count, kSsiZeroOffsetM - stroke_min_m, stroke_min_m, stroke_max_m);
}

std::uint32_t ssi_transducer_word(double y_m, double metres_per_count, const hal::SsiFormat& f,
                                  double stroke_min_m, double stroke_max_m) {
  const bool lost = y_m < stroke_min_m - kSsiZeroOffsetM || y_m > stroke_max_m + kSsiOverTravelM;
  if (lost) return hal::ssi_word(0, true, f);
  const double count = std::nearbyint((y_m - stroke_min_m + kSsiZeroOffsetM) / metres_per_count);
  return hal::ssi_word(static_cast<std::uint32_t>(count), false, f);
}

}  // namespace aquaservo::plant_sim
