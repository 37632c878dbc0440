// The flag table of `aquasim run`, filling a RunSpec and output paths.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "aquaservo/plant_sim/scenario.h"
#include "design_flags.h"
#include "sensor_options.h"

namespace aquaservo::aquasim {

/// A fully validated `aquasim run` command line.
struct RunOptions {
  plant_sim::RunSpec spec;
  double duration_s = 0.6;    ///< --duration; spec.ticks is derived from it
  std::string csv_path;       ///< empty: no CSV; "-": stdout
  std::string svg_path;       ///< empty: no SVG
  std::string json_path;      ///< empty: no JSON summary; "-": stdout
  SensorChoice sensor;        ///< sensor and estimator-design flags (sensor_options.h)
  std::string pil_elf;        ///< --pil: run the loop on this QEMU image
  std::string serial_device;  ///< --serial: run the loop on a board on this device
  // Setpoint sources (setpoint_flags.cc): which were given, and the values
  // checked only once the whole line is known.
  bool scenario_given = false;
  bool start_given = false;
  bool target_given = false;
  bool sine_given = false;
  bool profile_step = false;                  ///< --profile step
  std::vector<std::pair<double, float>> then; ///< --then T_S:M, in order given
  std::string trajectory_path;                ///< --trajectory FILE
  ParamFlags params;          ///< --params and the controller flags bound to its fields
  bool noise_given = false;   ///< --noise-std given (overrides sensor.noise_std_m)
  std::string plant_note;     ///< --plant nonlinear with --params: which cylinder (one line)
  bool allow_unstable = false;  ///< --allow-unstable: SIL may run a loop validate_design() refuses
  double unstable_radius = 0.0; ///< largest |eigenvalue| of the refused loop; 0 when the loop is stable
};

/// The table of `aquasim run`, bound to o (defaults shown are o's values).
cli::Command run_command(RunOptions& o);

/// Parses and validates argv[1..] (argv[0] = "run") into o; false when
/// --help was printed. Raises UsageError on the first problem.
bool parse_run_options(int argc, char** argv, RunOptions& o);

/// The checks and derived options of a parsed line (the second half of
/// parse_run_options(), for commands that take a subset of its flags, e.g.
/// `aquasim virtual-axis`). Raises UsageError on the first problem.
void finish_run_options(RunOptions& o);

/// The settings that tell one run from another, for figure titles:
/// "observer, paper K, Kp 2500 V/m, ideal converters, nominal plant, SIL".
std::string run_settings(const RunOptions& o);

/// Human name of an estimator ("observer", ...).
const char* estimator_name(core::Estimator e);

}  // namespace aquaservo::aquasim
