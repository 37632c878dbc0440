// The flags of `aquasim run`, parsed into a RunSpec and output paths.
#pragma once

#include <string>

#include "aquaservo/plant_sim/scenario.h"
#include "aquaservo/cli/cli.h"

namespace aquaservo::aquasim {

/// A fully validated `aquasim run` command line.
struct RunOptions {
  plant_sim::RunSpec spec;
  bool scenario_given = false;
  std::string csv_path;  ///< empty: no CSV
  std::string svg_path;  ///< empty: no SVG
  std::string pil_elf;        ///< --pil: run the loop on this QEMU image
  std::string serial_device;  ///< --serial: run the loop on a board on this device
};

/// Parses and validates argv[2..]; raises UsageError on the first problem.
RunOptions parse_run_options(int argc, char** argv);

/// Human name of an estimator ("observer", ...).
const char* estimator_name(core::Estimator e);

}  // namespace aquaservo::aquasim
