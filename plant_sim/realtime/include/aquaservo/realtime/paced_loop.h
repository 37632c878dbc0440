// The real-time mode of the host backend: the unchanged firmware loop
// (ControlLoop<HostSimBackend>) paced by a clock with absolute deadlines,
// the plant advancing one period per elapsed period.
//
// Each tick: sleep until the planned start, tick(planned) (the loop
// records latency, period and compute time itself), advance the plant one
// period, then apply the skip policy of schedule.h: every period passed
// over is a deadline miss, counted in the loop's records, and the plant
// advances through it holding the last valve command, as the real
// actuator would while a target misses its interrupt.
#pragma once

#include <atomic>
#include <cstdint>

#include "aquaservo/core/model.h"
#include "aquaservo/hal/host_sim_backend.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/plant_sim/scenario.h"
#include "aquaservo/realtime/schedule.h"

namespace aquaservo::realtime {

/// Counts of one paced run.
struct PacedResult {
  std::int64_t ticks = 0;    ///< ticks the loop ran
  std::int64_t periods = 0;  ///< periods of simulated (and real) time elapsed
  std::uint64_t missed = 0;  ///< periods skipped: periods - ticks
};

/// Nanoseconds per control period.
inline constexpr std::int64_t kPeriodNs = 1000000000 / hal::kTicksPerSecond;

/// A scenario run in real time against Clock, which provides now_ns(),
/// sleep_until(ns) and a static stamp(const void*) returning 32-bit ns.
/// Host-only; allocation-free once constructed.
template <class Clock>
class PacedLoop {
 public:
  /// Builds plant, backend and loop for spec (its controller must
  /// validate) and switches the backend's timestamp() to clock.
  PacedLoop(const plant_sim::RunSpec& spec, Clock& clock)
      : clock_(clock),
        plant_(plant_sim::scaled(core::kNominalPlant, spec.scales), core::kControlPeriodS),
        backend_(plant_, spec.converters),
        loop_(backend_) {
    plant_.reset_at_rest(plant_sim::targets(spec.scenario).start_m);
    backend_.set_time_source(&Clock::stamp, &clock_);
    loop_.configure(plant_sim::controller_config(spec));
  }
  PacedLoop(const PacedLoop&) = delete;
  PacedLoop& operator=(const PacedLoop&) = delete;

  /// Runs until `periods` periods have elapsed or stop becomes true. The
  /// first tick is planned one period after the call, as cyclictest does.
  PacedResult run(std::int64_t periods, const std::atomic<bool>* stop = nullptr) {
    PacedResult r;
    std::int64_t planned = clock_.now_ns() + kPeriodNs;
    while (r.periods < periods && (stop == nullptr || !stop->load(std::memory_order_relaxed))) {
      clock_.sleep_until(planned);
      loop_.tick(static_cast<std::uint32_t>(planned));
      backend_.advance();
      ++r.ticks;
      ++r.periods;
      const NextStart next = next_start(planned, clock_.now_ns(), kPeriodNs);
      if (next.skipped != 0) {
        loop_.timing().add_missed(next.skipped);
        for (std::uint32_t i = 0; i < next.skipped; ++i) backend_.advance();
        r.periods += next.skipped;
        r.missed += next.skipped;
      }
      planned = next.planned_ns;
    }
    return r;
  }

  /// The firmware loop; timing().read() is safe from another thread.
  const loop::ControlLoop<hal::HostSimBackend>& loop() const { return loop_; }
  /// The backend, for its tick count and valve state.
  const hal::HostSimBackend& backend() const { return backend_; }
  /// The simulated plant.
  const plant_sim::Plant& plant() const { return plant_; }

 private:
  Clock& clock_;
  plant_sim::Plant plant_;
  hal::HostSimBackend backend_;
  loop::ControlLoop<hal::HostSimBackend> loop_;
};

}  // namespace aquaservo::realtime
