// A magnetostrictive position transducer with an SSI interface: its
// resolution, frame format, measuring length and sampling latency. It
// produces the SPI word the board would receive (hal/ssi_frame.h); the
// simulator decodes it with the board's own decoder.
#pragma once

#include <cstdint>

#include "aquaservo/hal/converters.h"
#include "aquaservo/hal/ssi_frame.h"
#include "aquaservo/hal/stm32f4_front_end_settings.h"

namespace aquaservo::plant_sim {

/// Distance from the transducer's count 0 to the stroke's start (its null
/// zone), metres, as the board's SSI front end is built for: count 0, a
/// data line stuck low, lies outside the stroke.
inline constexpr double kSsiZeroOffsetM = hal::stm32f4::kSsiZeroOffsetM;
/// Measuring length beyond the stroke's end, metres. Outside
/// [stroke_min - kSsiZeroOffsetM, stroke_max + kSsiOverTravelM] the magnet is lost: the
/// transducer sets its error bit and sends count 0.
inline constexpr double kSsiOverTravelM = 0.025;

/// The position scaling of an SSI transducer of this resolution over the
/// stroke [stroke_min_m, stroke_max_m] (default the compiled-in 0..0.5 m):
/// hal::ssi_scale with count 0 kSsiZeroOffsetM before stroke_min_m.
hal::AdcScale ssi_position_scale(double metres_per_count, double stroke_min_m = 0.0,
                                 double stroke_max_m = 0.5);

/// The SPI word for position y_m: count = nearest (y - stroke_min + offset)
/// / res, error bit and count 0 outside the measuring length
/// [stroke_min - kSsiZeroOffsetM, stroke_max + kSsiOverTravelM].
std::uint32_t ssi_transducer_word(double y_m, double metres_per_count, const hal::SsiFormat& f,
                                  double stroke_min_m = 0.0, double stroke_max_m = 0.5);

}  // namespace aquaservo::plant_sim
