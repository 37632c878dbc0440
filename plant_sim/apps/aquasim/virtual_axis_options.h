// The options of `aquasim virtual-axis` (cmd_virtual_axis.cc).
#pragma once

#include <string>

#include "aquaservo/cli/cli.h"
#include "run_options.h"

namespace aquaservo::aquasim {

/// A parsed `aquasim virtual-axis` command line.
struct VirtualAxisOptions {
  RunOptions run;             ///< the plant, sensor and fault flags of `aquasim run`
  double speed = 1.0;         ///< ticks per wall millisecond; 0: as fast as possible
  double position_m = 0.25;   ///< where the piston starts, at rest
  double duration_s = 0.0;    ///< stop after this much axis time (0: run until a signal)
  std::string link_path, flash_path, control_path;
  int flash_erase_ms = 0, flash_word_us = 0;
  bool lateness = false;      ///< print the ticks' lateness at exit
  int priority = 50;          ///< SCHED_FIFO priority while paced at <= 10x (0: SCHED_OTHER)
};

/// The table of `aquasim virtual-axis`: the plant-side flags of `aquasim
/// run` (bound to o.run) and the shell's own.
cli::Command virtual_axis_command(VirtualAxisOptions& o);

}  // namespace aquaservo::aquasim
