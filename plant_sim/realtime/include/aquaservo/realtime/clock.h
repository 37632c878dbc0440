// The host's real-time clock for the paced loop: CLOCK_MONOTONIC read and
// slept on with absolute deadlines, as cyclictest does. Host-only.
#pragma once

#include <cstdint>

namespace aquaservo::realtime {

/// CLOCK_MONOTONIC in nanoseconds. Thread-safe; stateless.
class MonotonicClock {
 public:
  /// Nanoseconds since an arbitrary fixed origin.
  std::int64_t now_ns() const;
  /// Sleeps until now_ns() >= deadline_ns with clock_nanosleep(TIMER_ABSTIME),
  /// resuming after signals, so a late wake-up never shifts later deadlines.
  void sleep_until(std::int64_t deadline_ns);
  /// now_ns() truncated to 32 bits: the backend's timestamp() in real-time
  /// mode (HostSimBackend::set_time_source). self is unused.
  static std::uint32_t stamp(const void* self);
};

}  // namespace aquaservo::realtime
