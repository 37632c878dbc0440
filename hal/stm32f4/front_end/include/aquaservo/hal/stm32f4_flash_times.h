// Flash programming times of the STM32F407 (DS8626, "Flash memory
// programming", x32 parallelism, VDD 2.7-3.6 V), for what waits on them:
// the host tool that tells a person how long a parameter store may take,
// and the register model's flash. Pure constants.
//
// A parameter store (params/storage.h, param_flash.h) erases one 16 KiB
// sector and programs one record of params::kRecordWords words.
#pragma once

#include <cstddef>

namespace aquaservo::hal::stm32f4 {

inline constexpr double kErase16kTypS = 0.25;   ///< 16 KiB sector erase, typical
inline constexpr double kErase16kMaxS = 0.5;    ///< 16 KiB sector erase, maximum
inline constexpr double kErase64kMaxS = 1.1;    ///< 64 KiB sector erase, maximum
inline constexpr double kErase128kMaxS = 2.0;   ///< 128 KiB sector erase, maximum
inline constexpr double kProgramWordTypS = 16e-6;   ///< one 32-bit word, typical
inline constexpr double kProgramWordMaxS = 100e-6;  ///< one 32-bit word, maximum

/// Longest a store of words words into a 16 KiB sector takes at the
/// datasheet maxima: one erase, then the words, seconds.
constexpr double store_time_max_s(std::size_t words) {
  return kErase16kMaxS + static_cast<double>(words) * kProgramWordMaxS;
}
/// The same at the typical times.
constexpr double store_time_typ_s(std::size_t words) {
  return kErase16kTypS + static_cast<double>(words) * kProgramWordTypS;
}

}  // namespace aquaservo::hal::stm32f4
