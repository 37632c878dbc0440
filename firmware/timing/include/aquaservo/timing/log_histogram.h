// Fixed-size log-linear histogram of 32-bit durations.
//
// Values below 2^(kSubBits+1) get one bin each; above, every power of two
// is split into 2^kSubBits equal bins, so a bin is never wider than
// 1/2^kSubBits of its lower edge (3.1 % for the default 5 bits). The whole
// uint32 range is covered: nothing overflows and no value is dropped.
// Binning is a count-leading-zeros and a shift: no libm, no division, no
// heap; the same header runs in the tick interrupt of a target.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace aquaservo::timing {

/// Bin layout of a LogHistogram; pure, interrupt-safe.
template <unsigned kSubBits>
struct LogBins {
  static_assert(kSubBits >= 1 && kSubBits <= 12, "sub-bucket bits out of range");
  static constexpr std::uint32_t kSub = 1u << kSubBits;
  /// Number of bins needed to cover every uint32 value.
  static constexpr std::size_t kCount = (32u - kSubBits + 1u) * kSub;

  /// Bin index of value (any uint32).
  static constexpr std::size_t index(std::uint32_t v) {
    const unsigned width = static_cast<unsigned>(std::bit_width(v));
    if (width <= kSubBits + 1) return v;
    const unsigned shift = width - kSubBits - 1;  // group g = shift + 1
    return static_cast<std::size_t>(shift) * kSub + (v >> shift);
  }
  /// Smallest value that falls into bin i.
  static constexpr std::uint32_t lower(std::size_t i) {
    if (i < 2 * kSub) return static_cast<std::uint32_t>(i);
    const std::size_t shift = i / kSub - 1;
    return static_cast<std::uint32_t>(i - shift * kSub) << shift;
  }
  /// Largest value that falls into bin i.
  static constexpr std::uint32_t upper(std::size_t i) {
    if (i < 2 * kSub) return static_cast<std::uint32_t>(i);
    const std::size_t shift = i / kSub - 1;
    return lower(i) + ((std::uint32_t{1} << shift) - 1u);
  }
};

static_assert(LogBins<5>::index(63) == 63 && LogBins<5>::index(64) == 64);
static_assert(LogBins<5>::index(65) == 64 && LogBins<5>::index(66) == 65);
static_assert(LogBins<5>::index(0xFFFFFFFFu) == LogBins<5>::kCount - 1);
static_assert(LogBins<5>::lower(LogBins<5>::index(1000000)) <= 1000000 &&
              LogBins<5>::upper(LogBins<5>::index(1000000)) >= 1000000);

/// Word access for a histogram with no concurrent reader: plain loads and
/// stores. Pure, interrupt-safe.
struct PlainWords {
  /// Reads one word.
  static constexpr std::uint32_t load(const std::uint32_t& w) { return w; }
  /// Writes one word.
  static constexpr void store(std::uint32_t& w, std::uint32_t v) { w = v; }
};

/// Nearest rank of quantile q in (0, 1) among n > 0 samples: ceil(q * n),
/// at least 1. Pure, interrupt-safe.
constexpr std::uint64_t nearest_rank(double q, std::uint64_t n) {
  const double want = q * static_cast<double>(n);
  std::uint64_t rank = static_cast<std::uint64_t>(want);
  if (static_cast<double>(rank) < want) ++rank;
  return rank == 0 ? 1 : rank;
}

/// A plain copy of a histogram: what a reader works on. Counts saturate at
/// UINT32_MAX instead of wrapping (2^32 ticks is 49.7 days at 1 kHz).
/// All-zero when empty, so a static instance lives in .bss, not in flash.
template <unsigned kSubBits = 5>
struct HistogramData {
  /// The bin layout.
  using Bins = LogBins<kSubBits>;
  /// Samples per bin; bins[Bins::index(v)] counts value v.
  std::array<std::uint32_t, Bins::kCount> bins{};
  /// Samples added (saturating).
  std::uint32_t count = 0;
  std::uint32_t min = 0;  ///< valid only when count > 0
  std::uint32_t max = 0;  ///< valid only when count > 0

  /// Adds one value. O(1), no branches beyond saturation; interrupt-safe
  /// for a single writer. Words says how each word is read and written
  /// (PlainWords here; TimingRecorder passes relaxed atomics).
  template <class Words = PlainWords>
  constexpr void add(std::uint32_t v) {
    std::uint32_t& b = bins[Bins::index(v)];
    const std::uint32_t bv = Words::load(b);
    if (bv != 0xFFFFFFFFu) Words::store(b, bv + 1u);
    const std::uint32_t c = Words::load(count);
    if (c == 0 || v < Words::load(min)) Words::store(min, v);
    if (v > Words::load(max)) Words::store(max, v);
    if (c != 0xFFFFFFFFu) Words::store(count, c + 1u);
  }

  /// Value at quantile q in [0, 1]: the lower edge of the first bin whose
  /// cumulative count reaches ceil(q * count), clamped to [min, max], so it
  /// under-reads by less than one bin width. 0 when empty. Host/reader use.
  constexpr std::uint32_t quantile(double q) const {
    if (count == 0) return 0;
    if (q <= 0.0) return min;
    if (q >= 1.0) return max;
    const std::uint64_t rank = nearest_rank(q, count);
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < bins.size(); ++i) {
      seen += bins[i];
      if (seen >= rank) {
        const std::uint32_t v = Bins::lower(i);
        return v < min ? min : (v > max ? max : v);
      }
    }
    return max;
  }
};

}  // namespace aquaservo::timing
