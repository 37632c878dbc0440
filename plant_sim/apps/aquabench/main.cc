// aquabench: timing benchmarks of the firmware loop on the host and target.
#include "aquaservo/cli/tool.h"
#include "commands.h"

int main(int argc, char** argv) {
  using namespace aquaservo::aquabench;
  return aquaservo::cli::run_tool(
      "aquabench", "timing benchmarks of the firmware loop",
      {{"jitter", "the loop at 1 kHz in real time: latency, period, compute, missed deadlines", cmd_jitter},
       {"step", "nanoseconds per control step and per plant period", cmd_step},
       {"sim", "lockstep simulation speed", cmd_sim},
       {"montecarlo", "nonlinear plants drawn in stated ranges: fraction settled, settling times", cmd_montecarlo},
       {"family-mc", "the data-sheet family drawn +-20 %: designs accepted, runs stable, settle times, margins", cmd_family_mc},
       {"target", "instructions per step on the Cortex-M4F (QEMU), flash, RAM, stack", cmd_target},
       {"alarms", "no-false-alarm sweep: 10,000 seeded fault-free supervised runs", cmd_alarms},
       {"faults", "fault sweep: 10,000 seeded supervised runs with a fault, judged by the true position",
        cmd_faults}},
      argc, argv);
}
