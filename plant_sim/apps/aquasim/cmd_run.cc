// `aquasim run`: one closed-loop scenario, summary on stdout, optional CSV
// and SVG written only after the run completed.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "aquaservo/plant_sim/figures.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/plant_sim/svg.h"
#include "commands.h"
#include "run_options.h"

namespace aquaservo::aquasim {

using namespace cli;

int cmd_run(int argc, char** argv) {
  RunOptions o;
  if (!parse_run_options(argc, argv, o)) return 0;
  // With --csv - the CSV owns stdout; the summary lines go to stderr.
  std::ostream& report = o.csv_path == "-" ? std::cerr : std::cout;
  if (o.spec.converters.noise_std_m > 0.0)
    report << "sensor noise " << cli::shortest(o.spec.converters.noise_std_m) << " m (std), seed "
           << o.spec.converters.seed << "\n";

  plant_sim::Trace trace;
  if (o.pil_elf.empty() && o.serial_device.empty()) {
    trace = plant_sim::run_sil(o.spec);
  } else {
    // Processor in the loop: the same loop on the target, the plant here.
    const plant_sim::PilLink link{o.pil_elf.empty() ? plant_sim::PilLink::Kind::kSerial
                                                    : plant_sim::PilLink::Kind::kQemu,
                                  o.pil_elf.empty() ? o.serial_device : o.pil_elf};
    plant_sim::PilResult pil = plant_sim::run_pil(o.spec, link);
    if (!pil.ok) throw RunError(pil.error);
    trace = std::move(pil.trace);
  }

  const double start_m = plant_sim::targets(o.spec.scenario).start_m;
  plant_sim::print_summary(report, plant_sim::summarize(trace, start_m));
  if (!o.csv_path.empty()) {
    std::ostringstream csv;
    plant_sim::write_csv(csv, trace);
    write_output("--csv", o.csv_path, csv.str());
  }
  if (!o.svg_path.empty()) {
    const char* est = estimator_name(o.spec.controller.estimator);
    std::vector<plant_sim::Panel> panels = plant_sim::response_panels(trace);
    for (auto& p : plant_sim::state_panels(trace, std::string("estimate (") + est + ")"))
      panels.push_back(p);
    const std::string title = std::string(o.spec.scenario == plant_sim::Scenario::kShort
                                              ? "Short trajectory 0.275 -> 0.280 m"
                                              : "Long trajectory 0.250 -> 0.280 m") +
                              ", estimator: " + est;
    write_output("--svg", o.svg_path, plant_sim::render_svg(title, panels));
  }
  return 0;
}

}  // namespace aquaservo::aquasim
