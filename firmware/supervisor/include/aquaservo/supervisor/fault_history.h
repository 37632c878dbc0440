// The last 8 faults (CiA 301 0x1003 "pre-defined error field", as Moog
// keeps it): code, tick of occurrence, and the value that tripped it.
// Fixed-size ring, no heap; cleared only by an explicit command.
#pragma once

#include <array>
#include <cstdint>

#include "aquaservo/supervisor/fault_code.h"

namespace aquaservo::supervisor {

/// One recorded fault.
struct FaultRecord {
  FaultCode code = FaultCode::kNone;  ///< what tripped
  std::uint32_t tick = 0;             ///< tick count at which the monitor tripped
  float value = 0.0f;                 ///< the monitored value that tripped it, in the monitor's unit
};

/// Ring of the last kFaultHistoryDepth faults. Single-context: written by
/// the tick, read by the link handler that does not preempt it.
class FaultHistory {
 public:
  static constexpr std::size_t kDepth = 8;  ///< entries kept

  /// Appends r, overwriting the oldest entry when full.
  constexpr void push(const FaultRecord& r) {
    entries_[next_] = r;
    next_ = (next_ + 1) % kDepth;
    if (count_ < kDepth) ++count_;
    ++total_;
  }

  /// Number of entries held, 0..8.
  constexpr std::size_t size() const { return count_; }

  /// Faults recorded since the last clear(), including overwritten ones.
  constexpr std::uint32_t total() const { return total_; }

  /// Entry i, 0 = newest; a default record for i >= size().
  constexpr FaultRecord at(std::size_t i) const {
    if (i >= count_) return FaultRecord{};
    return entries_[(next_ + kDepth - 1 - i) % kDepth];
  }

  /// Forgets every entry: only on an explicit clear command.
  constexpr void clear() { *this = FaultHistory{}; }

 private:
  std::array<FaultRecord, kDepth> entries_{};
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  std::uint32_t total_ = 0;
};

}  // namespace aquaservo::supervisor
