// The outer shell of aquasim and aquabench: dispatches to a command,
// provides `tool help [command]`, `tool --help`, `tool <command> --help`,
// and turns every failure into one line on stderr and a documented exit
// code (errors.h). Nothing escapes: not std::bad_alloc under `ulimit -v`,
// not std::system_error from a thread that cannot start.
#pragma once

#include <string>
#include <vector>

namespace aquaservo::cli {

/// One command of a tool; run gets argv[0] = the command's name.
struct ToolCommand {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv);
};

/// main() of a tool: returns the exit code.
int run_tool(const char* tool, const char* summary, const std::vector<ToolCommand>& commands,
             int argc, char** argv);

}  // namespace aquaservo::cli
