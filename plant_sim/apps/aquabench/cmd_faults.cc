// aquabench faults: the seeded fault sweep of issue 16. 10,000 supervised
// runs (seeds 1..10000, fault_sweep.h: stuck, offset 0.5-2 mm, valve stuck,
// load jam; every estimator and both observer gains; at rest, near the
// setpoint and during profiled moves; mid-stroke and within 2 mm of both
// end stops), each judged by the plant's true position; a progress line on
// stderr, the summary on stdout; exit 1 if any run fails.
#include <chrono>
#include <cstdio>
#include <string>

#include "aquaservo/cli/cli.h"
#include "aquaservo/cli/flag_table.h"
#include "aquaservo/plant_sim/fault_sweep.h"
#include "commands.h"

namespace aquaservo::aquabench {

int cmd_faults(int argc, char** argv) {
  const cli::Command cmd{"aquabench faults",
                         "fault sweep: 10,000 seeded supervised runs with an injected fault, judged by the "
                         "true piston position (docs/supervisor.md)",
                         {},
                         ""};
  if (!cli::parse(cmd, argc, argv)) return 0;
  constexpr std::uint64_t kRuns = 10000, kFirstSeed = 1;
  const auto t0 = std::chrono::steady_clock::now();  // benchmark wall time, not firmware time
  const plant_sim::FaultSweepSummary s = plant_sim::run_fault_sweep(kFirstSeed, kRuns, [](std::uint64_t i) {
    if ((i + 1) % 500 == 0 || i + 1 == kRuns)
      std::fprintf(stderr, "\rfaults: %llu / %llu runs", static_cast<unsigned long long>(i + 1),
                   static_cast<unsigned long long>(kRuns));
  });
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "\n");
  std::printf("fault sweep: seeds %llu..%llu, %llu runs: %llu missed, %llu late, %llu outside the stroke, "
              "%llu false alarms before the injection, %llu never observable",
              static_cast<unsigned long long>(kFirstSeed), static_cast<unsigned long long>(kFirstSeed + kRuns - 1),
              static_cast<unsigned long long>(s.runs), static_cast<unsigned long long>(s.missed),
              static_cast<unsigned long long>(s.late), static_cast<unsigned long long>(s.outside),
              static_cast<unsigned long long>(s.early), static_cast<unsigned long long>(s.unobservable));
  if (!s.ok()) std::printf(" (first failing seed %llu)", static_cast<unsigned long long>(s.first_bad_seed));
  std::printf("; worst latency ticks: stuck %lld, offset %lld, valve-stuck %lld, load-jam %lld; "
              "closest to an end stop %.3f mm; %.2f s wall\n",
              static_cast<long long>(s.worst_latency[static_cast<std::size_t>(plant_sim::FaultKind::kStuck)]),
              static_cast<long long>(s.worst_latency[static_cast<std::size_t>(plant_sim::FaultKind::kOffset)]),
              static_cast<long long>(s.worst_latency[static_cast<std::size_t>(plant_sim::FaultKind::kValveStuck)]),
              static_cast<long long>(s.worst_latency[static_cast<std::size_t>(plant_sim::FaultKind::kLoadJam)]),
              s.closest_to_end_m * 1e3, secs);
  return s.ok() ? 0 : 1;
}

}  // namespace aquaservo::aquabench
