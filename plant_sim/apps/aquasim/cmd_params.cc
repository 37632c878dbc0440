// `aquasim params`: prints a parameter file (the defaults, or --params FILE
// with the other flags applied), or with --reference the field table as
// Markdown for docs/commissioning.md.
#include <cstdio>
#include <string>

#include "aquaservo/cli/cli.h"
#include "aquaservo/plant_sim/param_file.h"
#include "commands.h"

namespace aquaservo::aquasim {

using namespace cli;

Command params_command(ParamsOptions& o) {
  return {"aquasim params",
          "prints a parameter file: the compiled-in defaults, or --params FILE with the field "
          "flags applied; --reference prints the field table (key, unit, range, default) as Markdown", {
      params_flag(o.params),
      field_flag("--kp", "V_PER_M", "design.kp_v_per_m", o.params, "outer-loop position gain Kp"),
      field_flag("--pf", "RAD_S", "design.differentiator_bandwidth_rad_s", o.params,
                 "differentiator filter pole (section 6)"),
      field_flag("--design", "", "design.feedback", o.params,
                 "gains: the paper's continuous K, or the discrete pole placement Kd"),
      field_flag("--estimator", "", "design.estimator", o.params, "state estimate the loop uses"),
      option("--reference", o.reference, "print the field reference table instead of a file"),
      output("--out", o.out, "write the file here instead of stdout"),
  }, ""};
}

int cmd_params(int argc, char** argv) {
  ParamsOptions o;
  if (!parse(params_command(o), argc, argv)) return 0;
  const std::string text = o.reference ? plant_sim::param_reference_markdown()
                                       : plant_sim::format_param_file(o.params.resolve(),
                                                                   o.params.physical ? &*o.params.physical
                                                                                     : nullptr);
  if (o.out.empty()) std::fputs(text.c_str(), stdout);
  else write_output("--out", o.out, text);
  return 0;
}

}  // namespace aquaservo::aquasim
