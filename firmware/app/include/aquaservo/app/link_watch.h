// The link monitor: in HOLD or ACTIVE, a master that sends no valid
// command or heartbeat for timeout_ticks triggers the configured reaction.
// Pure: the caller says when the master was last heard and what time it
// is now, in one unit (ticks on a board with its own tick source, board
// timestamps where the host paces the ticks and a silent host means no
// ticks at all). It becomes one of the supervisor's monitors.
#pragma once

#include <atomic>
#include <cstdint>

#include "aquaservo/protocol/device_messages.h"

namespace aquaservo::app {

/// The link monitor's configuration.
struct LinkWatchConfig {
  /// 50 ms: a master that heartbeats every 10-20 ms may lose two frames;
  /// at the valve's 0.1 m/s speed limit the axis moves at most 5 mm before
  /// the reaction.
  std::uint32_t timeout_ticks = 50;
  protocol::Reaction reaction = protocol::Reaction::kDisable;
};

/// Accepted timeouts: 2 ms (one lost tick) to 60 s; pure.
constexpr bool valid(const LinkWatchConfig& c) {
  return c.timeout_ticks >= 2 && c.timeout_ticks <= 60000 &&
         (c.reaction == protocol::Reaction::kHold || c.reaction == protocol::Reaction::kDisable);
}

/// Link silence detector. heard() from the main context, expired() from
/// the tick or the main context: last_ is one relaxed atomic word.
class LinkWatch {
 public:
  /// cfg must be valid(); main context, ticks masked.
  void configure(const LinkWatchConfig& cfg) { cfg_ = cfg; }
  const LinkWatchConfig& config() const { return cfg_; }

  /// The master was heard at now (caller's unit).
  void heard(std::uint32_t now) { last_.store(now, std::memory_order_relaxed); }

  /// True when at least timeout_ticks have passed since heard(); now and
  /// the last heard() in the same unit, units_per_tick of them per tick
  /// (1 for ticks). Wrapping uint32 arithmetic: checks must come more
  /// often than once per wrap (71 min of 1 MHz timestamps at worst).
  bool expired(std::uint32_t now, std::uint32_t units_per_tick) const {
    const std::uint32_t silent = now - last_.load(std::memory_order_relaxed);
    return static_cast<std::uint64_t>(silent) >=
           static_cast<std::uint64_t>(cfg_.timeout_ticks) * units_per_tick;
  }

 private:
  LinkWatchConfig cfg_{};
  std::atomic<std::uint32_t> last_{0};
};

}  // namespace aquaservo::app
