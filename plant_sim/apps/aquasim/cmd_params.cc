// `aquasim params`: prints a parameter file (the defaults, or --params FILE
// with the other flags applied), or with --reference the field table as
// Markdown for docs/commissioning.md.
#include <cstdio>
#include <string>

#include "aquaservo/cli/cli.h"
#include "aquaservo/plant_sim/param_file.h"
#include "commands.h"
#include "design_flags.h"

namespace aquaservo::aquasim {

using namespace cli;

int cmd_params(int argc, char** argv) {
  ParamFlags flags;
  bool reference = false;
  std::string out;
  Args args(argc, argv, 2);
  std::string f;
  while (args.next_flag(f)) {
    if (f == "--reference") reference = true;
    else if (f == "--out") {
      out = args.value(f);
      require_creatable(f, out);
    } else if (!flags.take(f, args)) throw UsageError("params: unknown flag '" + f + "'");
  }
  const std::string text =
      reference ? plant_sim::param_reference_markdown() : plant_sim::format_param_file(flags.resolve());
  if (out.empty()) std::fputs(text.c_str(), stdout);
  else write_output("--out", out, text);
  return 0;
}

}  // namespace aquaservo::aquasim
