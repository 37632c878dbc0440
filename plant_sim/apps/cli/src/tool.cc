#include "aquaservo/cli/tool.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <new>

#include "aquaservo/cli/errors.h"

namespace aquaservo::cli {
namespace {

void overview(const char* tool, const char* summary, const std::vector<ToolCommand>& commands) {
  std::printf("usage: %s <command> [flags]\n  %s\n\ncommands:\n", tool, summary);
  for (const ToolCommand& c : commands) std::printf("  %-10s %s\n", c.name, c.summary);
  std::printf("\n`%s help <command>` or `%s <command> --help` lists a command's flags with units,\n"
              "defaults and accepted ranges. Exit codes: 0 success, 1 run-time failure (the run,\n"
              "the target link or writing an output failed), 2 refused command line (nothing ran).\n",
              tool, tool);
}

std::string names(const std::vector<ToolCommand>& commands) {
  std::string s;
  for (const ToolCommand& c : commands) s += (s.empty() ? "" : "|") + std::string(c.name);
  return s;
}

}  // namespace

int run_tool(const char* tool, const char* summary, const std::vector<ToolCommand>& commands,
             int argc, char** argv) {
  const char* where = tool;
  std::string prefix = tool;
  try {
    if (argc < 2)
      throw UsageError("no command given (" + names(commands) + "); `" + std::string(tool) +
                       " help` lists them");
    std::string name = argv[1];
    char help_flag[] = "--help";
    char* help_argv[2] = {nullptr, help_flag};
    int sub_argc = argc - 1;
    char** sub_argv = argv + 1;
    if (name == "--help" || name == "-h" || name == "help") {
      const bool help_of_help = name == "help" && argc == 3 &&
                                (std::string(argv[2]) == "--help" || std::string(argv[2]) == "-h");
      if (name != "help" || argc == 2 || help_of_help) {
        if (argc > 2 && !help_of_help) throw UsageError("'" + name + "' takes no further arguments");
        overview(tool, summary, commands);
        return 0;
      }
      if (argc > 3) throw UsageError("help takes one command name");
      name = argv[2];
      help_argv[0] = argv[2];
      sub_argc = 2;
      sub_argv = help_argv;
    }
    for (const ToolCommand& c : commands)
      if (name == c.name) {
        prefix = std::string(tool) + " " + c.name;
        where = c.name;
        return c.run(sub_argc, sub_argv);
      }
    throw UsageError("unknown command '" + name + "' (expected " + names(commands) + ")");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: error: %s\n", prefix.c_str(), e.what());
    return kUsageExit;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: error: out of memory\n", prefix.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", prefix.c_str(), e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: error: unexpected failure in %s\n", prefix.c_str(), where);
  }
  return kFailureExit;
}

}  // namespace aquaservo::cli
