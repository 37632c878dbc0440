// aquasim's subcommands; each parses its own flags (see cli.h) and returns
// the process exit code.
#pragma once

namespace aquaservo::aquasim {

/// `aquasim design [--json] [--pf RAD_S]`: the paper's design, computed.
int cmd_design(int argc, char** argv);

/// `aquasim run --scenario short|long [...]`: one closed-loop run.
int cmd_run(int argc, char** argv);

/// `aquasim paper --out DIR`: every simulated figure plus the results table.
int cmd_paper(int argc, char** argv);

}  // namespace aquaservo::aquasim
