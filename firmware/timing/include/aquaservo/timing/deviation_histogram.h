// Histogram of values that cluster around a known reference, such as the
// loop period around its nominal 1 ms: the deviation from the reference is
// binned on each side, so resolution follows the size of the deviation
// (under 1 us for a 20 us deviation) rather than the size of the value
// (16 us for a plain 1 ms value). Same bins, same rules as HistogramData.
#pragma once

#include <cstdint>

#include "aquaservo/timing/log_histogram.h"

namespace aquaservo::timing {

/// Two one-sided histograms of |value - reference|. Plain data for readers;
/// TimingRecorder writes it through add() with relaxed atomic word access.
template <unsigned kSubBits = 5>
struct DeviationHistogramData {
  HistogramData<kSubBits> early;  ///< reference - value, for value < reference
  HistogramData<kSubBits> late;   ///< value - reference, for value >= reference
  std::uint32_t reference = 0;    ///< the value deviations are taken from

  /// Adds one value. O(1); interrupt-safe for a single writer. Words as in
  /// HistogramData::add; reference is constant once set, so read plainly.
  template <class Words = PlainWords>
  constexpr void add(std::uint32_t v) {
    if (v < reference) early.template add<Words>(reference - v);
    else late.template add<Words>(v - reference);
  }
  /// Samples added (saturating).
  constexpr std::uint32_t count() const {
    const std::uint64_t n = std::uint64_t{early.count} + late.count;
    return n > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(n);
  }
  /// Smallest value added; 0 when empty.
  constexpr std::uint32_t min() const {
    if (early.count != 0) return reference - early.max;
    return late.count != 0 ? reference + late.min : 0;
  }
  /// Largest value added; 0 when empty.
  constexpr std::uint32_t max() const {
    if (late.count != 0) return reference + late.max;
    return early.count != 0 ? reference - early.min : 0;
  }

  /// Value at quantile q in [0, 1], nearest rank, read at the bin edge
  /// nearer the reference (so it under-reads the deviation by less than one
  /// bin) and clamped to [min, max]. 0 when empty. Reader use.
  constexpr std::uint32_t quantile(double q) const {
    const std::uint64_t n = std::uint64_t{early.count} + late.count;
    if (n == 0) return 0;
    if (q <= 0.0) return min();
    if (q >= 1.0) return max();
    const std::uint64_t rank = nearest_rank(q, n);
    std::uint32_t v = max();
    if (rank <= early.count) {
      // Ascending values run through the early side from its largest deviation down.
      std::uint64_t seen = 0;
      for (std::size_t i = early.bins.size(); i-- > 0;) {
        seen += early.bins[i];
        if (seen >= rank) {
          v = reference - HistogramData<kSubBits>::Bins::lower(i);
          break;
        }
      }
    } else {
      const std::uint64_t r = rank - early.count;
      std::uint64_t seen = 0;
      for (std::size_t i = 0; i < late.bins.size(); ++i) {
        seen += late.bins[i];
        if (seen >= r) {
          v = reference + HistogramData<kSubBits>::Bins::lower(i);
          break;
        }
      }
    }
    return v < min() ? min() : (v > max() ? max() : v);
  }
};

}  // namespace aquaservo::timing
