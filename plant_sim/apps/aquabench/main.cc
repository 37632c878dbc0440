// aquabench: timing benchmarks of the firmware loop on the host.
#include <cstdio>
#include <cstring>
#include <string>

#include "aquaservo/cli/cli.h"
#include "cmd_target.h"
#include "commands.h"

namespace {

constexpr const char* kUsage =
    "usage: aquabench <command> [flags]\n"
    "  jitter [--seconds N] [--priority P] [--cpu C] [--json FILE] [--svg FILE]\n"
    "         [--compare-cyclictest]\n"
    "      run the loop at 1 kHz in real time (default 10 s, SCHED_FIFO 80) and print\n"
    "      wake-up latency, period and compute-time percentiles and missed deadlines\n"
    "  step [--iterations N] [--json FILE]\n"
    "      nanoseconds per control step per estimator and per plant period\n"
    "      (median of 31 batches of N steps, with p10/p90)\n"
    "  sim [--seed S] [--json FILE]\n"
    "      lockstep speed: 1 s short/long scenarios, batch of 1000 varied runs\n"
    "  target --elf IMAGE [--json FILE] [--iterations N] [--build-dir DIR] [--board-elf ELF]\n"
    "      instructions per control step on the Cortex-M4F (QEMU -icount), flash, RAM, stack\n"
    "      (--build-dir: IMAGE's build tree, for the stack; default the one holding its bin/)\n"
    "  alarms\n"
    "      no-false-alarm sweep: 10,000 seeded fault-free supervised runs (docs/supervisor.md)\n";

struct Command {
  const char* name;
  int (*run)(int, char**);
};

constexpr Command kCommands[] = {
    {"jitter", aquaservo::aquabench::cmd_jitter},
    {"step", aquaservo::aquabench::cmd_step},
    {"sim", aquaservo::aquabench::cmd_sim},
    {"target", aquaservo::aquabench::cmd_target},
    {"alarms", aquaservo::aquabench::cmd_alarms},
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs("aquabench: error: no command given (jitter|step|sim|target|alarms); aquabench --help lists the flags\n",
               stderr);
    return aquaservo::cli::kUsageExit;
  }
  const std::string name = argv[1];
  if (name == "help" || name == "--help" || name == "-h") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  std::string known;
  for (const Command& c : kCommands) {
    if (name == c.name) {
      try {
        return c.run(argc - 1, argv + 1);
      } catch (const aquaservo::cli::UsageError& e) {
        std::fprintf(stderr, "aquabench %s: %s\n", c.name, e.what());
        return aquaservo::cli::kUsageExit;
      }
    }
    known += known.empty() ? c.name : std::string("|") + c.name;
  }
  std::fprintf(stderr, "aquabench: unknown command '%s' (expected %s)\n", name.c_str(),
               known.c_str());
  return aquaservo::cli::kUsageExit;
}
