// The options of `aquasim virtual-axis` (cmd_virtual_axis.cc).
#pragma once

#include <string>

#include "aquaservo/cli/cli.h"
#include "aquaservo/plant_sim/fault_injector.h"
#include "aquaservo/plant_sim/plant_model.h"
#include "aquaservo/plant_sim/sensors.h"
#include "run_options.h"
#include "virtual_axis_shell.h"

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
  std::string image;          ///< --image: the firmware on this QEMU image instead of the host
};

/// The table of `aquasim virtual-axis`: the plant-side flags of `aquasim
/// run` (bound to o.run) and the shell's own.
cli::Command virtual_axis_command(VirtualAxisOptions& o);

/// The `--image` axis (cmd_virtual_axis_image.cc): QEMU runs elf in link
/// mode, the shell ticks it with the plant's samples and relays the bench
/// master's frames from pty_fd. Returns the ticks run; on a link failure
/// err holds one line.
std::int64_t run_image_axis(const std::string& elf, plant_sim::PlantModel& plant,
                            plant_sim::FaultInjector& faults, const plant_sim::ConverterOptions& conv,
                            int pty_fd, const Pacer& pacer, Lateness& late, ControlFile& control,
                            std::int64_t end_tick, std::string& err);

}  // namespace aquaservo::aquasim
