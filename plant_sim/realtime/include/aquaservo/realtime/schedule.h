// The late-tick policy of the paced loop, as pure arithmetic on absolute
// nanosecond deadlines (no clock is read here, so tests can feed it any
// timeline).
//
// Policy: skip. Tick k is planned at t_k = t_0 + k T. When it ends at time
// e, the next tick is planned at the first grid point t_j >= e with j > k.
// Every grid point passed over is a missed deadline, counted once; the
// grid itself never moves, so the loop cannot drift. This is what the
// target does: a timer interrupt that is still pending when the previous
// handler overruns fires once, and the periods in between are lost.
#pragma once

#include <cstdint>

namespace aquaservo::realtime {

/// Where the paced loop goes after a tick.
struct NextStart {
  std::int64_t planned_ns;  ///< absolute start of the next tick
  std::uint32_t skipped;    ///< grid points passed over (deadline misses)
};

/// Next planned start after a tick planned at planned_ns that ended at
/// end_ns, on a grid of period_ns (> 0). Pure.
constexpr NextStart next_start(std::int64_t planned_ns, std::int64_t end_ns,
                               std::int64_t period_ns) {
  const std::int64_t next = planned_ns + period_ns;
  if (end_ns <= next) return {next, 0};
  const std::int64_t passed = (end_ns - next + period_ns - 1) / period_ns;
  return {next + passed * period_ns, static_cast<std::uint32_t>(passed)};
}

static_assert(next_start(0, 500, 1000).planned_ns == 1000);
static_assert(next_start(0, 1000, 1000).skipped == 0);
static_assert(next_start(0, 1001, 1000).planned_ns == 2000 &&
              next_start(0, 1001, 1000).skipped == 1);
static_assert(next_start(0, 3500, 1000).planned_ns == 4000 &&
              next_start(0, 3500, 1000).skipped == 3);

}  // namespace aquaservo::realtime
