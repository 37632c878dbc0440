// Where the axis was when each fault was recorded: the supervisor's fault
// history (supervisor/fault_history.h, CiA 301 0x1003) keeps a fault's
// code, tick and tripping value, not the position, and the supervisor is
// not the technician's to change. So the application watches the
// history's running total after every supervised tick and, when it grew,
// notes the tick of the newest entry with the measured position here; the
// fault-detail request matches the two by tick. A ring of the same depth
// as the history, so every held entry can still be matched. Pure, O(1)
// per tick (one compare while nothing happens), no heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace aquaservo::technician {

/// One noted fault: its tick and the measured position then.
struct FaultPosition {
  std::uint32_t tick = 0;    ///< supervised tick of the fault
  float position_m = 0.0f;   ///< last valid measured position at that tick, metres
};

/// The positions of the last kDepth faults, matched by tick.
class FaultContext {
 public:
  static constexpr std::size_t kDepth = 8;  ///< = supervisor::FaultHistory::kDepth

  /// After a supervised tick: total is the history's running total, tick
  /// its newest entry's tick, position_m the measured position. Notes one
  /// entry when the total grew (several faults in one tick share their
  /// tick, so one note serves them all); follows a clear (total fell).
  constexpr void observe(std::uint32_t total, std::uint32_t tick, float position_m) {
    if (total == seen_total_) return;
    if (total > seen_total_) {
      entries_[next_] = {tick, position_m};
      next_ = (next_ + 1) % kDepth;
      if (count_ < kDepth) ++count_;
    }
    seen_total_ = total;
  }

  /// The position noted for a fault at tick; false when none was (a boot
  /// entry, or one older than the ring).
  constexpr bool find(std::uint32_t tick, float& position_m) const {
    for (std::size_t i = 0; i < count_; ++i) {
      const FaultPosition& e = entries_[(next_ + kDepth - 1 - i) % kDepth];
      if (e.tick == tick) {
        position_m = e.position_m;
        return true;
      }
    }
    return false;
  }

  /// Takes total as seen without noting it: the entries a board records
  /// at boot (reset cause, backup clock) have no position.
  constexpr void start(std::uint32_t total) { seen_total_ = total; }

  /// Forgets every note (the history was cleared); total restarts at 0.
  constexpr void clear() { *this = FaultContext{}; }

 private:
  std::array<FaultPosition, kDepth> entries_{};
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  std::uint32_t seen_total_ = 0;
};

// Noted, found by tick, a clear forgets.
static_assert([] {
  FaultContext c;
  c.observe(1, 42, 0.3f);
  float y = 0.0f;
  const bool found = c.find(42, y) && y == 0.3f && !c.find(41, y);
  c.observe(0, 0, 0.0f);
  c.observe(1, 7, 0.1f);
  return found && c.find(7, y) && y == 0.1f;
}());

}  // namespace aquaservo::technician
