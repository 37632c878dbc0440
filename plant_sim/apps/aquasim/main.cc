// aquasim: the host simulator front end. Runs the firmware control loop
// against the plant model in lockstep and reproduces the paper.
#include "aquaservo/cli/tool.h"
#include "commands.h"

int main(int argc, char** argv) {
  using namespace aquaservo::aquasim;
  return aquaservo::cli::run_tool(
      "aquasim", "host simulator: the firmware control loop against the plant model",
      {{"design", "design and check a parameter set: gains, poles, noise gain, margins", cmd_design},
       {"params", "print a parameter file (the defaults, or --params FILE with overrides)", cmd_params},
       {"family", "the data-sheet family's table: derivations, default designs, margins, settle times", cmd_family},
       {"run", "one closed-loop run (SIL, or PIL with --pil/--serial)", cmd_run},
       {"paper", "regenerate the paper's figures and results table", cmd_paper},
       {"identify-run", "the plant-identification experiment in SIL, as a trace CSV", cmd_identify_run},
       {"identify", "fit Kqa, wn, delta to an identification trace", cmd_identify},
       {"faults", "the fault campaign: every injected fault, its detection and reaction", cmd_faults},
       {"plot", "overlay runs written by run --csv in one SVG", cmd_plot},
       {"board", "drive a board over the link: status, faults, enable/hold/disable, move", cmd_board},
       {"virtual-axis", "the firmware against the plant simulator, as a board on a pseudo-terminal", cmd_virtual_axis},
       {"freqresp", "frequency response (closed loop y/r, plant y/u) by stepped sines in SIL, with the model", cmd_freqresp}},
      argc, argv);
}
