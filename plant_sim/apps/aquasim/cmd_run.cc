// `aquasim run`: one closed-loop scenario, summary on stdout, optional CSV
// and SVG written only after the run completed.
#include <cmath>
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

namespace {

std::string jnum(double v) { return std::isfinite(v) ? shortest(v) : std::string("null"); }

// The settings and the summary figures of one run, one JSON object.
std::string run_json(const RunOptions& o, const plant_sim::Summary& s, const plant_sim::Trace& t) {
  const core::ControllerConfig& c = o.spec.controller;
  const plant_sim::ConverterOptions& v = o.spec.converters;
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(plant_sim::command_hash(t)));
  std::string j = "{\n  \"scenario\": \"";
  j += o.spec.scenario == plant_sim::Scenario::kShort ? "short" : "long";
  j += "\",\n  \"settings\": {\"estimator\": \"" + std::string(estimator_name(c.estimator)) +
       "\", \"design\": \"" + (c.design == core::Design::kPaper ? "paper" : "discrete") +
       "\", \"kp_v_per_m\": " + shortest(c.kp_v_per_m) + ", \"pf_rad_s\": " + shortest(c.pf_rad_s) +
       ", \"observer_x0_m\": " + (c.observer_x0_given ? shortest(c.observer_x0_m) : std::string("null")) +
       ", \"wn_scale\": " + shortest(o.spec.scales.wn) + ", \"kqa_scale\": " + shortest(o.spec.scales.kqa) +
       ", \"delta_scale\": " + shortest(o.spec.scales.delta) + ", \"duration_s\": " + shortest(o.duration_s) +
       ", \"adc_bits\": " + std::to_string(v.adc_bits) + ", \"dac_bits\": " + std::to_string(v.dac_bits) +
       ", \"noise_std_m\": " + shortest(v.noise_std_m) + ", \"seed\": " + std::to_string(v.seed) +
       ", \"target\": \"" + (!o.pil_elf.empty() ? "qemu" : !o.serial_device.empty() ? "serial" : "sil") + "\"}";
  j += ",\n  \"summary\": {\"settled\": " + std::string(s.settled ? "true" : "false") +
       ", \"settling_time_s\": " + (s.settled ? jnum(s.settling_time_s) : std::string("null")) +
       ", \"overshoot_pct\": " + jnum(s.overshoot_pct) + ", \"saturation_time_s\": " + jnum(s.saturation_time_s) +
       ", \"final_error_m\": " + jnum(s.final_error_m) +
       ", \"max_position_est_error_m\": " + jnum(s.max_position_est_error_m) +
       ", \"max_velocity_est_error_mps\": " + jnum(s.max_velocity_est_error_mps) +
       ", \"iae_velocity_est_m\": " + jnum(s.iae_velocity_est_m) + ", \"activity_from_s\": " + jnum(s.activity_from_s) +
       ", \"u_std_v\": " + jnum(s.u_std_v) + ", \"u_peak_to_peak_v\": " + jnum(s.u_peak_to_peak_v) +
       ", \"valve_travel_v_per_s\": " + jnum(s.valve_travel_v_per_s) +
       ", \"position_jitter_m\": " + jnum(s.position_jitter_m) + "}";
  j += ",\n  \"rows\": " + std::to_string(t.rows.size()) + ", \"command_hash\": \"" + hash + "\"\n}\n";
  return j;
}

}  // namespace

int cmd_run(int argc, char** argv) {
  RunOptions o;
  if (!parse_run_options(argc, argv, o)) return 0;
  // With --csv - or --json - that file owns stdout; the summary lines go to stderr.
  std::ostream& report = o.csv_path == "-" || o.json_path == "-" ? std::cerr : std::cout;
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
    if (!pil.ok && pil.refused) throw UsageError(pil.error);
    if (!pil.ok) throw RunError(pil.error);
    trace = std::move(pil.trace);
  }

  const double start_m = plant_sim::targets(o.spec.scenario).start_m;
  const plant_sim::Summary summary = plant_sim::summarize(trace, start_m);
  plant_sim::print_summary(report, summary);
  if (!o.json_path.empty()) write_output("--json", o.json_path, run_json(o, summary, trace));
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
    const plant_sim::StepTargets tg = plant_sim::targets(o.spec.scenario);
    const std::string title = std::string(o.spec.scenario == plant_sim::Scenario::kShort ? "Short" : "Long") +
                              " trajectory " + shortest(tg.start_m) + " -> " + shortest(tg.setpoint_m) +
                              " m\n" + run_settings(o);
    write_output("--svg", o.svg_path, plant_sim::render_svg(title, panels));
  }
  return 0;
}

}  // namespace aquaservo::aquasim
