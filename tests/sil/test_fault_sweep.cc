// The fault sweep (issue 16), seeded sample: seeds 1..500 of
// fault_sweep_spec() (stuck, offset 0.5-2 mm, valve stuck, load jam; every
// estimator, both observer gains; at rest, near the setpoint, during
// profiled moves; mid-stroke and within 2 mm of both end stops). Every
// observable fault is detected within 20 ms (jam 200 ms) of the tick it
// can be seen, no fault is taken before the injection, and the TRUE piston
// never leaves [0, 0.5] m. `aquabench faults` runs 10 000.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "aquaservo/plant_sim/fault_sweep.h"
#include "check.h"

using namespace aquaservo;

int main() {
  // SWEEP_DEBUG=N: each failing run of seeds 1..N, for diagnosis.
  if (std::getenv("SWEEP_DEBUG") != nullptr) {
    const std::uint64_t last = std::strtoull(std::getenv("SWEEP_DEBUG"), nullptr, 10);
    for (std::uint64_t seed = 1; seed <= last; ++seed) {
      const plant_sim::FaultSweepRun r = plant_sim::fault_sweep_run(seed);
      const plant_sim::RunSpec spec = plant_sim::fault_sweep_spec(seed);
      const bool bad = (r.detect_tick < 0 && r.observable) || r.latency_ticks > plant_sim::sweep_latency_bound(r.kind) ||
                       r.early || !r.inside_stroke;
      if (!bad) continue;
      std::printf("seed %llu %s estimator %d gain %d setpoint %d %.4f -> %.4f t %.3f param %.5f noise %.1e: "
                  "detect %lld code %d observable +%lld latency %lld early %d\n",
                  static_cast<unsigned long long>(seed), std::string(plant_sim::fault_name(r.kind)).c_str(),
                  static_cast<int>(spec.controller.estimator), static_cast<int>(spec.controller.observer_gain),
                  static_cast<int>(spec.setpoint.kind), spec.setpoint.start_m, spec.setpoint.target_m,
                  spec.faults[0].t_s, spec.faults[0].param, spec.converters.noise_std_m,
                  static_cast<long long>(r.detect_tick), r.fault_code,
                  static_cast<long long>(r.observable_tick - r.inject_tick), static_cast<long long>(r.latency_ticks),
                  r.early_code);
    }
  }
  const plant_sim::FaultSweepSummary s = plant_sim::run_fault_sweep(1, 500, {});
  std::printf("runs %llu: missed %llu, late %llu, outside %llu, early %llu, unobservable %llu (first bad seed %llu); "
              "closest to an end stop %.3f mm\n",
              static_cast<unsigned long long>(s.runs), static_cast<unsigned long long>(s.missed),
              static_cast<unsigned long long>(s.late), static_cast<unsigned long long>(s.outside),
              static_cast<unsigned long long>(s.early), static_cast<unsigned long long>(s.unobservable),
              static_cast<unsigned long long>(s.first_bad_seed), s.closest_to_end_m * 1e3);
  CHECK(s.runs == 500);
  CHECK(s.missed == 0);
  CHECK(s.late == 0);
  CHECK(s.outside == 0);
  CHECK(s.early == 0);
  // The sample reaches the ends: some run came within 2.5 mm of an end stop.
  CHECK(s.closest_to_end_m < 0.0025);
  return test::finish("test_fault_sweep");
}
