// The seeded fault sweep of issue 16: stuck sensor, offset (0.5-2 mm),
// valve stuck and load jam, injected at seeded times into seeded
// configurations (every estimator, both observer gains, sensor noise
// 0..10 um), at rest, near the setpoint or during a profiled move, in
// mid-stroke or within 2 mm of either end stop. Each run is judged by the
// plant's true position: detected within 20 ms of the tick the fault is
// observable (jam: 200 ms) and the piston never outside [0, 0.5] m.
// `aquabench faults` runs 10 000 seeds, test_fault_sweep a sample of 500.
// Host-only.
#pragma once

#include <cstdint>
#include <functional>

#include "aquaservo/plant_sim/fault_campaign.h"

namespace aquaservo::plant_sim {

/// The run of seed: its kind, configuration, position, motion and time.
RunSpec fault_sweep_spec(std::uint64_t seed);

/// Detection bound of kind k, ticks after the observable tick: 200 for a
/// load jam, 20 for the others (issue 16's numbers).
std::int64_t sweep_latency_bound(FaultKind k);

/// One run of the sweep, judged.
struct FaultSweepRun {
  FaultKind kind = FaultKind::kStuck;
  std::int64_t inject_tick = 0;      ///< first tick the fault acts
  std::int64_t observable_tick = 0;  ///< first tick it can be seen (stuck, jam: 0.5 mm of commanded travel since)
  bool observable = false;           ///< that tick lies inside the run
  std::int64_t detect_tick = -1;     ///< first fault taken at or after the injection (-1: none)
  std::int64_t latency_ticks = -1;   ///< detect - observable, 0 if before (-1: not detected)
  std::uint8_t fault_code = 0;       ///< supervisor::FaultCode taken
  bool early = false;                ///< a fault taken before the injection
  std::uint8_t early_code = 0;       ///< its supervisor::FaultCode
  bool stroke_before = false;        ///< a stroke fault before the injection, the true piston past a soft limit (not a false alarm)
  bool inside_stroke = true;         ///< the true piston stayed in [0, 0.5] m
  double closest_to_end_m = 1.0;     ///< smallest distance of the true piston to an end stop
};

/// Runs and judges seed's run.
FaultSweepRun fault_sweep_run(std::uint64_t seed);

/// Outcome of a sweep.
struct FaultSweepSummary {
  std::uint64_t runs = 0;         ///< runs done
  std::uint64_t unobservable = 0; ///< the fault never had an effect the run could see (a stuck reading at rest)
  std::uint64_t missed = 0;       ///< observable and not detected
  std::uint64_t late = 0;         ///< detected beyond its bound
  std::uint64_t outside = 0;      ///< the true piston left [0, 0.5] m
  std::uint64_t early = 0;        ///< a fault taken before the injection (false alarm)
  std::uint64_t stroke_before = 0;  ///< a true soft-limit overrun before the injection (FaultSweepRun::stroke_before)
  std::uint64_t first_bad_seed = 0;       ///< seed of the first failing run (0: none)
  std::int64_t worst_latency[kFaultKindCount] = {};  ///< per kind, ticks
  double closest_to_end_m = 1.0;  ///< smallest distance of the true piston to an end stop
  /// True when every observable fault was caught in time, inside the stroke, without false alarm.
  bool ok() const { return missed == 0 && late == 0 && outside == 0 && early == 0; }
};

/// Runs seeds [first, first + n); progress(i) after each run (may be empty).
FaultSweepSummary run_fault_sweep(std::uint64_t first, std::uint64_t n,
                                  const std::function<void(std::uint64_t)>& progress);

}  // namespace aquaservo::plant_sim
