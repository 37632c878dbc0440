// The debounce every monitor uses: an up/down counter. A violating tick
// adds two, a clean tick takes one off (floor 0); the monitor trips while
// the counter is at twice its debounce. A steady violation trips after
// debounce ticks, as a timer would; unlike a "true for T" timer (or a
// symmetric counter) it also trips on a fault that spends more than a third
// of its time outside the window, such as a growing oscillation. Pure.
#pragma once

#include <cstdint>

namespace aquaservo::supervisor {

/// Up/down persistence counter; interrupt-safe to read, one writer.
struct Persistence {
  std::uint16_t count = 0;  ///< 2 x violating - clean ticks, 0..2 debounce

  /// Counts one tick; true while tripped (count reached 2 debounce).
  constexpr bool update(bool violating, std::uint16_t debounce) {
    const std::uint32_t top = 2u * debounce;
    if (violating) {
      count = static_cast<std::uint16_t>(count + 2u >= top ? top : count + 2u);
    } else if (count > 0) {
      --count;
    }
    return count >= top;
  }

  /// Back to 0 (monitor not evaluated in this state).
  constexpr void clear() { count = 0; }
};

}  // namespace aquaservo::supervisor
