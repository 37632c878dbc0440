// aquabench's commands. Each has a flag table built bound to its options
// (aquaservo/cli/flag_table.h) and a run function that gets argv[0] = its
// own name and returns the exit code (errors.h).
#pragma once

#include <cstdint>
#include <string>

#include "aquaservo/cli/cli.h"
#include "aquaservo/realtime/rt_setup.h"

namespace aquaservo::aquabench {

/// Options of `aquabench jitter`.
struct JitterOptions {
  int seconds = 10;
  realtime::RtRequest rt{};
  std::string json_path, svg_path;
  bool compare = false;
};

/// Options of `aquabench step`.
struct StepOptions {
  std::uint64_t iterations = 100000;
  std::string json_path;
};

/// Options of `aquabench sim`.
struct SimOptions {
  std::uint64_t seed = 1;
  std::string json_path;
};

/// Options of `aquabench target`.
struct TargetOptions {
  std::string elf;
  std::string json_path;
  std::string build_dir;
  std::string board_elf;
  std::string m0_elf;   ///< the qemu-m0 (microbit, Cortex-M0) image, measured beside
  bool census = false;  ///< also the supervised tick census of each QEMU image
  std::uint32_t iterations = 20000;
};

/// The flag tables, bound to the options they fill.
/// Options of `aquabench montecarlo`.
struct MonteCarloOptions {
  int plants = 10000;
  std::uint64_t seed = 1;
  double integral_rad_s = 0.0;  ///< --integral: every loop's integral action (0: off)
  std::string json_path;
  std::string svg_path;
};

cli::Command montecarlo_command(MonteCarloOptions& o);
cli::Command jitter_command(JitterOptions& o);
cli::Command step_command(StepOptions& o);
cli::Command sim_command(SimOptions& o);
cli::Command target_command(TargetOptions& o);

/// Paced 1 kHz loop: latency, period and compute percentiles, deadline
/// misses; optionally beside cyclictest at the same settings.
int cmd_jitter(int argc, char** argv);

/// Nanoseconds per control step for each estimator and per plant period.
int cmd_step(int argc, char** argv);

/// Lockstep simulation speed: 1 s scenarios and a seeded batch of runs.
int cmd_sim(int argc, char** argv);

/// Nonlinear plants drawn in documented ranges through both steps:
/// fraction settled and the settling-time distribution.
int cmd_montecarlo(int argc, char** argv);

/// `aquabench family-mc`: Monte Carlo over the data-sheet family (cmd_family_mc.cc).
int cmd_family_mc(int argc, char** argv);

/// The control step's cost on the Cortex-M4F instruction set (QEMU
/// mps2-an386 under -icount shift=0) and the image's flash, RAM and stack.
int cmd_target(int argc, char** argv);

/// No-false-alarm sweep: 10,000 seeded fault-free supervised runs.
int cmd_alarms(int argc, char** argv);

/// Fault sweep (issue 16): 10,000 seeded supervised runs with an injected fault.
int cmd_faults(int argc, char** argv);

}  // namespace aquaservo::aquabench
