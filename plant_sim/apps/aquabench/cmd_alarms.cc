// aquabench alarms: the no-false-alarm sweep of issue 8. 10,000 seeded
// fault-free supervised runs (seeds 1..10000: short or long step, wn and
// Kqa +-20 %, delta +-50 %, sensor noise 0..10 um, drawn uniformly), then
// issue 16's grid of 100,000 (alarm_grid.h); progress lines on stderr,
// the summaries on stdout.
#include <chrono>
#include <cstdio>

#include "aquaservo/cli/cli.h"
#include "aquaservo/cli/flag_table.h"
#include "aquaservo/plant_sim/alarm_grid.h"
#include "aquaservo/plant_sim/fault_campaign.h"
#include "commands.h"

namespace aquaservo::aquabench {

int cmd_alarms(int argc, char** argv) {
  const cli::Command cmd{"aquabench alarms",
                         "no-false-alarm sweep: 10,000 seeded fault-free supervised runs "
                         "(docs/supervisor.md)",
                         {},
                         ""};
  if (!cli::parse(cmd, argc, argv)) return 0;
  constexpr std::uint64_t kRuns = 10000, kFirstSeed = 1;
  const auto t0 = std::chrono::steady_clock::now();  // benchmark wall time, not firmware time
  const plant_sim::FalseAlarmSummary s =
      plant_sim::run_false_alarm_sweep(kFirstSeed, kRuns, [](std::uint64_t i) {
        if ((i + 1) % 500 == 0 || i + 1 == kRuns)
          std::fprintf(stderr, "\ralarms: %llu / %llu runs", static_cast<unsigned long long>(i + 1),
                       static_cast<unsigned long long>(kRuns));
      });
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "\n");
  std::printf("no-false-alarm sweep: seeds %llu..%llu, %llu runs of 0.6 s, %llu with a fault",
              static_cast<unsigned long long>(kFirstSeed),
              static_cast<unsigned long long>(kFirstSeed + kRuns - 1),
              static_cast<unsigned long long>(s.runs), static_cast<unsigned long long>(s.alarms));
  if (s.alarms != 0)
    std::printf(" (first: seed %llu, fault code %d)", static_cast<unsigned long long>(s.first_alarm_seed),
                s.first_alarm_code);
  std::printf("; %.2f s wall\n", secs);
  // The grid of issue 16 (alarm_grid.h): every configuration a user can reach.
  constexpr std::uint64_t kGridRuns = 100000;
  const auto g0 = std::chrono::steady_clock::now();
  const plant_sim::FalseAlarmSummary g = plant_sim::run_alarm_grid(kFirstSeed, kGridRuns, [](std::uint64_t i) {
    if ((i + 1) % 5000 == 0 || i + 1 == kGridRuns)
      std::fprintf(stderr, "\rgrid: %llu / %llu runs", static_cast<unsigned long long>(i + 1),
                   static_cast<unsigned long long>(kGridRuns));
  });
  const double gsecs = std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
  std::fprintf(stderr, "\n");
  std::printf("no-false-alarm grid: seeds %llu..%llu, %llu runs (estimators, observer gains, Kp 300-6000, "
              "sensors, plant spread, steps, moves, sines, trajectories), %llu refused up front, %llu with a fault",
              static_cast<unsigned long long>(kFirstSeed), static_cast<unsigned long long>(kFirstSeed + kGridRuns - 1),
              static_cast<unsigned long long>(g.runs), static_cast<unsigned long long>(g.refused),
              static_cast<unsigned long long>(g.alarms));
  if (g.alarms != 0)
    std::printf(" (first: seed %llu, fault code %d)", static_cast<unsigned long long>(g.first_alarm_seed),
                g.first_alarm_code);
  std::printf("; %.2f s wall\n", gsecs);
  return s.alarms == 0 && g.alarms == 0 ? 0 : 1;
}

}  // namespace aquaservo::aquabench
