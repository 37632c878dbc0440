// aquasim's subcommands; each parses its own flags (see cli.h) and returns
// the process exit code.
#pragma once

namespace aquaservo::aquasim {

/// `aquasim design [--params FILE] [--json] [--kp ..] [--pf ..] [--wn-scale ..] ...`:
/// the design of a parameter set, checked; exit 2 when it is refused.
int cmd_design(int argc, char** argv);

/// `aquasim params [--params FILE] [--out FILE] [--reference]`: a parameter file.
int cmd_params(int argc, char** argv);

/// `aquasim run --scenario short|long [...]`: one closed-loop run.
int cmd_run(int argc, char** argv);

/// `aquasim paper --out DIR`: every simulated figure plus the results table.
int cmd_paper(int argc, char** argv);

}  // namespace aquaservo::aquasim
