// Per-tick timing records of the control loop: wake-up latency, period and
// compute time, each into a fixed-size histogram with min/max/count, plus
// the count of missed deadlines.
//
// Concurrency contract: exactly one writer, the context that runs the tick
// (the timer interrupt on a target, the paced thread on a host). Any number
// of readers elsewhere (a background loop, a monitoring thread) take a
// consistent copy with read() while the loop keeps running. A sequence
// counter guards the data: the writer makes it odd before an update and
// even after; a reader copies and retries if the counter was odd or moved.
// The writer never waits. Every shared word is accessed through 32-bit
// relaxed atomics (plain loads and stores on x86-64 and Cortex-M4, no
// LDREX/STREX, no locks), so the copy is free of data races in the C++
// memory model.
#pragma once

#include <atomic>
#include <cstdint>
#include <initializer_list>

#include "aquaservo/timing/deviation_histogram.h"
#include "aquaservo/timing/log_histogram.h"

namespace aquaservo::timing {

/// A consistent copy of the records, in the backend's timestamp units
/// (ns on a host, CPU cycles on a target), with kSubBits sub-bucket bits
/// per power of two (5: 896 bins per histogram; a board short of RAM
/// chooses fewer, hal::MemorySizes). Plain data: copy, keep, compare.
template <unsigned kSubBits = 5>
struct BasicTimingSnapshot {
  HistogramData<kSubBits> latency;  ///< actual start minus planned start
  DeviationHistogramData<kSubBits> period;  ///< actual start minus previous actual start,
                                            ///< binned around the nominal period
  HistogramData<kSubBits> compute;  ///< end of write minus start of read
  std::uint32_t missed = 0; ///< deadlines missed (periods skipped)
};

/// The snapshot of the default (host, Cortex-M4F) resolution.
using TimingSnapshot = BasicTimingSnapshot<>;

/// The four histograms of the records (one type for every resolution).
enum class TimingPart : std::uint8_t { kLatency = 0, kPeriodEarly = 1, kPeriodLate = 2, kCompute = 3 };

/// The loop's timing records. One writer (the tick context), lock-free
/// readers. Fixed size, no heap.
template <unsigned kSubBits = 5>
class BasicTimingRecorder {
 public:
  /// Sub-bucket bits of every histogram.
  static constexpr unsigned kSubBucketBits = kSubBits;
  /// This recorder's snapshot type.
  using Snapshot = BasicTimingSnapshot<kSubBits>;
  /// This recorder's histogram type.
  using Histogram = HistogramData<kSubBits>;

  /// nominal_period: the tick period in timestamp units; periods are
  /// binned by their deviation from it (0 bins them as plain values).
  explicit BasicTimingRecorder(std::uint32_t nominal_period = 0) {
    data_.period.reference = nominal_period;
  }

  /// Records one tick from three timestamps of the same free-running clock
  /// (uint32, wrapping; intervals must be shorter than one wrap). A start
  /// before its plan (a clock that does not honour the plan) records 0 ns
  /// latency rather than a wrapped huge value. Writer context only; O(1).
  void record(std::uint32_t planned, std::uint32_t start, std::uint32_t end) {
    begin_write();
    const std::uint32_t late = start - planned;
    data_.latency.template add<RelaxedWords>(static_cast<std::int32_t>(late) < 0 ? 0u : late);
    if (has_prev_) data_.period.template add<RelaxedWords>(start - prev_start_);
    data_.compute.template add<RelaxedWords>(end - start);
    end_write();
    prev_start_ = start;
    has_prev_ = true;
  }

  /// Counts n missed deadlines (saturating). Writer context only.
  void add_missed(std::uint32_t n) {
    begin_write();
    const std::uint32_t m = load(data_.missed);
    store(data_.missed, m > 0xFFFFFFFFu - n ? 0xFFFFFFFFu : m + n);
    end_write();
  }

  /// Clears every record and starts a new measurement window; the next
  /// tick records no period. Writer context only (or with the loop stopped).
  void reset() {
    begin_write();
    for_each_word([](std::uint32_t& w) { store(w, 0); });
    end_write();
    has_prev_ = false;
  }

  /// The sequence counter: even between writes, +2 per record; a reader
  /// that starts a copy right after it moved has a whole period before the
  /// next write. Any context.
  std::uint32_t sequence() const { return seq_.load(std::memory_order_acquire); }

  /// One attempt at a consistent copy; false if the writer was active.
  /// Any context; never blocks the writer.
  bool try_read(Snapshot& out) const {
    return try_copy([&] { copy_into(out); });
  }

  /// The four histograms of the records, for try_read_part().
  using Part = TimingPart;

  /// Histogram p of snapshot s (a TimingSnapshot, const or not): the one
  /// place a Part is mapped to its histogram. Pure.
  template <class Snapshot>
  static constexpr auto& histogram(Snapshot& s, Part p) {
    switch (p) {
      case Part::kLatency: return s.latency;
      case Part::kPeriodEarly: return s.period.early;
      case Part::kPeriodLate: return s.period.late;
      case Part::kCompute: break;
    }
    return s.compute;
  }

  /// One attempt at a consistent copy of one histogram (a quarter of
  /// try_read()'s work: short enough to fit between two ticks on a slow
  /// board); false if the writer was active. Any context.
  bool try_read_part(Part p, Histogram& out) const {
    return try_copy([&] { copy_hist(histogram(data_, p), out); });
  }

  /// Missed deadlines so far (one word: always consistent). Any context.
  std::uint32_t missed() const { return load(data_.missed); }
  /// The period histograms' reference (constant after construction).
  std::uint32_t period_reference() const { return data_.period.reference; }

  /// Copies the records, retrying while the writer is mid-update. The
  /// reader must never preempt the writer (on a target: call it below the
  /// tick interrupt's priority), else it would spin on an odd counter.
  Snapshot read() const {
    Snapshot out;
    while (!try_read(out)) {
    }
    return out;
  }

 private:
  // Word access shared with readers: 32-bit relaxed atomics.
  struct RelaxedWords {
    static std::uint32_t load(const std::uint32_t& w) {
      // atomic_ref needs a non-const referent; the object itself is never const.
      return std::atomic_ref<std::uint32_t>(const_cast<std::uint32_t&>(w))
          .load(std::memory_order_relaxed);
    }
    static void store(std::uint32_t& w, std::uint32_t v) {
      std::atomic_ref<std::uint32_t>(w).store(v, std::memory_order_relaxed);
    }
  };
  static std::uint32_t load(const std::uint32_t& w) { return RelaxedWords::load(w); }
  static void store(std::uint32_t& w, std::uint32_t v) { RelaxedWords::store(w, v); }

  void begin_write() {
    seq_.store(seq_.load(std::memory_order_relaxed) + 1u, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
  }
  void end_write() {
    seq_.store(seq_.load(std::memory_order_relaxed) + 1u, std::memory_order_release);
  }

  template <class F>
  void for_each_word(F f) {
    for (Histogram* h :
         {&data_.latency, &data_.period.early, &data_.period.late, &data_.compute}) {
      for (std::uint32_t& b : h->bins) f(b);
      f(h->count);
      f(h->min);
      f(h->max);
    }
    f(data_.missed);
  }

  // The reader's side of the sequence counter: copy() once, true when no
  // write began or ran meanwhile (the copy is consistent).
  template <class Copy>
  bool try_copy(Copy copy) const {
    const std::uint32_t s1 = seq_.load(std::memory_order_acquire);
    if ((s1 & 1u) != 0) return false;
    copy();
    std::atomic_thread_fence(std::memory_order_acquire);
    return seq_.load(std::memory_order_relaxed) == s1;
  }

  static void copy_hist(const Histogram& from, Histogram& to) {
    for (std::size_t i = 0; i < from.bins.size(); ++i) to.bins[i] = load(from.bins[i]);
    to.count = load(from.count);
    to.min = load(from.min);
    to.max = load(from.max);
  }
  void copy_into(Snapshot& out) const {
    copy_hist(data_.latency, out.latency);
    copy_hist(data_.period.early, out.period.early);
    copy_hist(data_.period.late, out.period.late);
    out.period.reference = data_.period.reference;  // constant after construction
    copy_hist(data_.compute, out.compute);
    out.missed = load(data_.missed);
  }

  Snapshot data_{};
  std::atomic<std::uint32_t> seq_{0};
  std::uint32_t prev_start_ = 0;  // writer-only
  bool has_prev_ = false;         // writer-only
};

/// The recorder of the default (host, Cortex-M4F) resolution.
using TimingRecorder = BasicTimingRecorder<>;

}  // namespace aquaservo::timing
