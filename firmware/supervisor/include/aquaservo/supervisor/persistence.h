// The debounce every monitor uses: an up/down counter. A violating tick
// adds one, a clean tick takes one off (floor 0); the monitor trips while
// the counter is at its debounce. Unlike a "true for T" timer it also
// trips on a fault that oscillates in and out of its window. Pure.
#pragma once

#include <cstdint>

namespace aquaservo::supervisor {

/// Up/down persistence counter; interrupt-safe to read, one writer.
struct Persistence {
  std::uint16_t count = 0;  ///< net violating ticks, 0..debounce

  /// Counts one tick; true while tripped (count reached debounce).
  constexpr bool update(bool violating, std::uint16_t debounce) {
    if (violating) {
      if (count < debounce) ++count;
    } else if (count > 0) {
      --count;
    }
    return count >= debounce;
  }

  /// Back to 0 (monitor not evaluated in this state).
  constexpr void clear() { count = 0; }
};

}  // namespace aquaservo::supervisor
