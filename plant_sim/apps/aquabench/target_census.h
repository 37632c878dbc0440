// aquabench target's tick census: the whole supervised tick of a QEMU
// image, every tick of closed-loop supervised PIL runs (steps at rest and
// moving, the Kalman observer at 5 um of noise, eight of the nine fault
// kinds with their reactions), each tick's compute time as the image
// reports it under -icount shift=0 (one instruction per virtual ns).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/scenario.h"

namespace aquaservo::aquabench {

/// One image's census.
struct TickCensus {
  bool ok = false;
  std::string error;         ///< one line, when !ok
  std::uint32_t timestamp_hz = 0;
  std::int64_t ticks = 0;    ///< supervised ticks counted
  int runs = 0;              ///< PIL runs they came from
  /// Instructions per timestamp count (1e9 / timestamp_hz under shift=0):
  /// the resolution of every figure below.
  double instructions_per_count = 0.0;
  double median_instructions = 0.0;  ///< median tick, counts x resolution
  /// Worst tick, as an upper bound: (its count + 1) x resolution, since a
  /// tick of c counts took less than c + 1 of them.
  double max_instructions = 0.0;
  std::string worst_run;     ///< the run holding the worst tick
  std::int64_t worst_tick = 0;
};

/// Runs the census on the QEMU image at elf (machine from the image),
/// whose loop runs in `arithmetic` (fixed for the qemu-m0 image). The
/// overrun fault is left out: its compute time is the injected stall.
TickCensus tick_census(const std::string& elf, plant_sim::Arithmetic arithmetic);

}  // namespace aquaservo::aquabench
