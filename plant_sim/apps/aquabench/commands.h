// aquabench subcommands. Each gets argv with argv[0] = its own name and
// returns the process exit code (0, or 2 for bad input via UsageError).
#pragma once

namespace aquaservo::aquabench {

/// Paced 1 kHz loop: latency, period and compute percentiles, deadline
/// misses; optionally beside cyclictest at the same settings.
int cmd_jitter(int argc, char** argv);

/// Nanoseconds per control step for each estimator and per plant period.
int cmd_step(int argc, char** argv);

/// Lockstep simulation speed: 1 s scenarios and a seeded batch of runs.
int cmd_sim(int argc, char** argv);

/// No-false-alarm sweep: 10,000 seeded fault-free supervised runs.
int cmd_alarms(int argc, char** argv);

}  // namespace aquaservo::aquabench
