// How much RAM a board gives the loop's records: the trace capture's depth
// and the timing histograms' resolution. A board short of RAM (the 16 KiB
// nRF51822) declares a nested `struct MemorySizes` with both constants,
// chosen in its CMake; every other board gets the defaults. The firmware
// reads them through hal::memory_sizes<B>, never through an #if.
#pragma once

#include <concepts>
#include <cstddef>

namespace aquaservo::hal {

/// The sizes of a board that does not declare its own (host, Cortex-M4F).
struct DefaultMemorySizes {
  /// Ticks the trace capture ring holds (36 B each).
  static constexpr std::size_t kTraceDepth = 512;
  /// Sub-bucket bits of the timing histograms (5: 896 bins, 3.1 % wide;
  /// four histograms in the recorder and four in the download snapshot).
  static constexpr unsigned kTimingSubBits = 5;
};

/// B's sizes: B::MemorySizes where declared, else the defaults.
template <class B>
struct memory_sizes : DefaultMemorySizes {};

template <class B>
  requires requires {
    { B::MemorySizes::kTraceDepth } -> std::convertible_to<std::size_t>;
    { B::MemorySizes::kTimingSubBits } -> std::convertible_to<unsigned>;
  }
struct memory_sizes<B> {
  /// See DefaultMemorySizes.
  static constexpr std::size_t kTraceDepth = B::MemorySizes::kTraceDepth;
  /// See DefaultMemorySizes.
  static constexpr unsigned kTimingSubBits = B::MemorySizes::kTimingSubBits;
};

}  // namespace aquaservo::hal
