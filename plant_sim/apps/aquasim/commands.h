// aquasim's commands; each has a flag table (built bound to its options,
// see aquaservo/cli/flag_table.h) and a run function that gets argv[0] =
// the command's name and returns the exit code.
#pragma once

#include <string>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "aquaservo/core/config.h"
#include "design_flags.h"
#include "aquaservo/ident/experiment.h"
#include "aquaservo/plant_sim/identify_run.h"
#include "aquaservo/plant_sim/pil_session.h"
#include "aquaservo/plant_sim/sensors.h"
#include "sensor_options.h"

namespace aquaservo::aquasim {

/// Options of `aquasim design`.
struct DesignOptions {
  bool json = false;
  ParamFlags params;          ///< --params and the field flags
  double wn_scale = 1.0;      ///< multiplies plant.wn_rad_s
  double kqa_scale = 1.0;     ///< multiplies plant.kqa_m_per_s_per_v
  double delta_scale = 1.0;   ///< multiplies plant.damping
  plant_sim::ConverterOptions conv;  ///< the sensor the Kalman gain is designed for
  core::ControllerConfig cfg;        ///< Kalman design noise (filled from the sensor)
  SensorChoice sensor;               ///< the shared sensor flags
  plant_sim::Arithmetic arithmetic = plant_sim::Arithmetic::kFloat;  ///< --arithmetic: fixed adds the format report
};

/// Options of `aquasim params`.
struct ParamsOptions {
  ParamFlags params;      ///< --params and the field flags
  bool reference = false; ///< print the field reference (Markdown) instead
  std::string out;        ///< --out; empty: stdout
};

/// Options of `aquasim paper`.
struct PaperOptions {
  std::string out_dir;
};

/// Options of `aquasim identify-run`.
struct IdentifyRunOptions {
  plant_sim::IdentRunSpec spec;
  double duration_s = spec.ident.duration_ticks * core::kControlPeriodS;  ///< --duration (the experiment's default)
  std::string csv_path;
  std::string pil_elf;        ///< --pil: run it on the QEMU image
  std::string serial_device;  ///< --serial: run it on a board in link mode
};

/// Options of `aquasim identify`.
struct IdentifyOptions {
  std::string csv_path;
  std::string params_path;  ///< empty: no parameter file
};

/// The table of `aquasim identify-run`.
cli::Command identify_run_command(IdentifyRunOptions& o);
/// The table of `aquasim identify`.
cli::Command identify_command(IdentifyOptions& o);
/// Options of `aquasim faults`.
struct FaultsOptions {
  std::string out_dir;
};

/// The table of `aquasim faults`.
cli::Command faults_command(FaultsOptions& o);

/// `aquasim faults --out DIR`: the fault campaign, its table and figure.
int cmd_faults(int argc, char** argv);

/// Options of `aquasim plot`.
struct PlotOptions {
  std::vector<std::string> csv_paths;  ///< operands, in order
  std::vector<std::string> labels;     ///< --label, one per CSV or none
  std::string last_label;              ///< the --label being parsed
  std::string svg_path;
  std::string title;
};

/// The table of `aquasim design`.
cli::Command design_command(DesignOptions& o);
/// The table of `aquasim params`.
cli::Command params_command(ParamsOptions& o);
/// The table of `aquasim paper`.
cli::Command paper_command(PaperOptions& o);
/// The table of `aquasim plot`.
cli::Command plot_command(PlotOptions& o);

/// `aquasim plot CSV... --svg FILE [--label NAME]...`: runs overlaid.
int cmd_plot(int argc, char** argv);

/// `aquasim design [--params FILE] [--json] [--kp ..] [--wn-scale ..] ...`: the
/// design of a parameter set, checked; exit 2 when it is refused.
int cmd_design(int argc, char** argv);

/// `aquasim params [--params FILE] [--out FILE] [--reference]`: a parameter file.
int cmd_params(int argc, char** argv);

/// `aquasim run --scenario short|long [...]`: one closed-loop run.
int cmd_run(int argc, char** argv);

/// Options of `aquasim board`.
struct BoardOptions {
  std::vector<std::string> actions;
  std::string serial_device, pil_elf;
  float setpoint_m = 0.25f;
  double seconds = 1.0;
  int link_timeout_ms = 0;  ///< 0: leave the board's
  // Telemetry actions (board_telemetry.cc).
  int post_ticks = 128;        ///< trace-arm: ticks recorded after the trigger tick
  int trigger = 0;             ///< trace-arm: 0 fault (a fault or trace-trigger), 1 command only
  double freeze_wait_s = 2.0;  ///< trace-download: how long to wait for the capture to freeze
  std::string csv_path;        ///< trace-download: the CSV
  std::string json_path;       ///< timing: the JSON (empty: print only)
  // Identification actions (board_ident.cc).
  double ident_seconds = 0.5;  ///< ident-start: experiment length (the trace capture holds 512 ticks)
  ident::IdentConfig ident{};  ///< ident-start: amplitude, bias, bias ratio (the rest: defaults, hold = position)
  // Parameter actions (board_params.cc).
  ParamFlags params;           ///< params-apply/params-store: --params FILE
  // Technician actions (board_technician.cc, docs/technician.md).
  double test_volts = 0.5;      ///< valve-test: open-loop command, V (sign: the direction asked)
  double test_seconds = 0.7;    ///< valve-test: how long it drives
  double test_travel_m = 0.005; ///< valve-test: the piston stays within this of its start
  double null_seconds = 3.0;    ///< null-offset: how long the board averages the holding command
  double jog_velocity_mps = 0.01;  ///< jog: velocity, m/s (sign: direction)
  double jog_seconds = 0.5;        ///< jog: how long the jog frames keep coming
};

/// The table of `aquasim board`.
cli::Command board_command(BoardOptions& o);

/// Prints `aquasim board ACTION: why` on stderr (the line of a refusal or a
/// link failure of one action) and returns 1, the command's exit code.
int board_failed(const char* action, const std::string& why);
/// Runs one telemetry action of `aquasim board` (trace-arm, trace-trigger,
/// trace-download, timing) on an open session: 0 done, 1 refused or
/// failed (the reason printed), -1 not a telemetry action.
int board_telemetry_action(const std::string& action, plant_sim::PilSession& s,
                           const protocol::HelloReply& hello, const BoardOptions& o);
/// Runs one identification action of `aquasim board` (ident-start,
/// ident-abort, ident-status) on an open session: 0 done, 1 refused or
/// failed (the reason printed), -1 not an identification action.
int board_ident_action(const std::string& action, plant_sim::PilSession& s, const BoardOptions& o);
/// Runs one parameter action of `aquasim board` (params-apply,
/// params-store: stage every field of set, then apply / store; params-show:
/// print the board's active set as a parameter file) on an open session:
/// 0 done, 1 refused or failed (the board's reason printed), -1 not a
/// parameter action. A store first prints a "storing" line with the
/// board's datasheet store time, then the result with the time it took.
int board_params_action(const std::string& action, plant_sim::PilSession& s, const params::ParamSet& set,
                        protocol::BoardId board);
/// The device state's name in a status word ("ACTIVE", "FAULT_HOLD", ...).
const char* state_name(std::uint16_t status_word);
/// `aquasim virtual-axis [...]`: the firmware application against the
/// plant simulator, served as a board on a pseudo-terminal.
int cmd_virtual_axis(int argc, char** argv);
/// Runs one technician action of `aquasim board` (status, faults in
/// words, valve-test) on an open session: 0 done, 1 refused, failed or
/// (valve-test) a reversed valve or a fault, -1 not a technician action.
int board_technician_action(const std::string& action, plant_sim::PilSession& s, const BoardOptions& o);
/// The jog action (board_jog.cc): 0 done, 1 refused or failed.
int board_jog(plant_sim::PilSession& s, const BoardOptions& o);
/// Prints one labelled status line (`label: state NAME, T s since boot, ...`).
void board_print_status(const char* label, const protocol::DeviceStatus& s);
/// `aquasim board ACTION... --serial DEV|--pil IMAGE`: drive a board over the link.
int cmd_board(int argc, char** argv);
/// `aquasim identify-run --csv FILE [...]`: the identification experiment in SIL.
int cmd_identify_run(int argc, char** argv);

/// `aquasim identify --csv TRACE.csv [--params-out FILE]`: fit Kqa, wn, delta.
int cmd_identify(int argc, char** argv);

/// `aquasim paper --out DIR`: every simulated figure plus the results table.
int cmd_paper(int argc, char** argv);

/// `aquasim freqresp`: the frequency response in SIL (cmd_freqresp.cc).
int cmd_freqresp(int argc, char** argv);

/// `aquasim family`: the data-sheet family's table (cmd_family.cc).
int cmd_family(int argc, char** argv);

}  // namespace aquaservo::aquasim
