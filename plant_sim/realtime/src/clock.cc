#include "aquaservo/realtime/clock.h"

#include <cerrno>
#include <ctime>

namespace aquaservo::realtime {
namespace {

constexpr std::int64_t kNsPerS = 1000000000;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

}  // namespace

std::int64_t MonotonicClock::now_ns() const { return monotonic_ns(); }

void MonotonicClock::sleep_until(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

std::uint32_t MonotonicClock::stamp(const void*) {
  return static_cast<std::uint32_t>(monotonic_ns());
}

}  // namespace aquaservo::realtime
