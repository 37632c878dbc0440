// `aquasim run`: one closed-loop scenario, summary on stdout, optional CSV
// and SVG written only after the run completed.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/figures.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/plant_sim/run_metrics.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/plant_sim/svg.h"
#include "commands.h"
#include "run_figure.h"
#include "run_options.h"
#include "run_settings_json.h"
#include "target_flags.h"

namespace aquaservo::aquasim {

using namespace cli;

namespace {

bool kalman_observer(const core::ControllerConfig& c) {
  return c.estimator == core::Estimator::kObserver && c.observer_gain == core::ObserverGain::kKalman;
}

// The summary lines: the run's metrics by its kind.
void print_run_summary(std::ostream& report, const plant_sim::RunMetrics& m) { plant_sim::print_run_metrics(report, m); }

// The settings (run_settings_json.cc) and the run's metrics by its kind
// (run_metrics.h), one JSON object.
std::string run_json(const RunOptions& o, const plant_sim::RunMetrics& m, const plant_sim::Trace& t) {
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(plant_sim::command_hash(t)));
  std::string j = "{\n" + run_settings_json(o);
  j += ",\n  \"summary\": " + plant_sim::run_metrics_json(m);
  if (t.supervised) j += ",\n  \"supervisor\": " + plant_sim::supervision_json(t);
  j += ",\n  \"rows\": " + std::to_string(t.rows.size()) + ", \"command_hash\": \"" + hash + "\"\n}\n";
  return j;
}

}  // namespace

int cmd_run(int argc, char** argv) {
  RunOptions o;
  if (!parse_run_options(argc, argv, o)) return 0;
  // With --csv - or --json - that file owns stdout; the summary lines go to stderr.
  std::ostream& report = o.csv_path == "-" || o.json_path == "-" ? std::cerr : std::cout;
  const auto& conv = o.spec.converters;
  if (conv.noise_std_m > 0.0 || conv.adc_noise_lsb > 0.0)
    report << "sensor noise " << cli::shortest(conv.noise_std_m) << " m (std), converter noise "
           << cli::shortest(conv.adc_noise_lsb) << " LSB, seed " << conv.seed << "\n";
  if (!o.plant_note.empty()) report << o.plant_note << "\n";
  if (conv.sensor != plant_sim::PositionSensor::kIdeal)
    report << "sensor " << sensor_name(conv.sensor) << "\n";
  if (o.unstable_radius > 0.0) {
    char warn[240];
    std::snprintf(warn, sizeof warn,
                  "aquasim run: warning: --allow-unstable: the nominal closed loop is unstable at 1 kHz "
                  "(largest |eigenvalue| %.5f); the firmware refuses this loop: a simulation only\n",
                  o.unstable_radius);
    std::cerr << warn;
  }
  const auto& cfg = o.spec.controller;
  if (kalman_observer(cfg))
    report << "kalman observer designed for sigma " << cli::shortest(cfg.design_noise_std_m)
           << " m, q " << cli::shortest(cfg.design_resolution_m) << " m, disturbance "
           << cli::shortest(cfg.disturbance_v_rt_hz) << " V/sqrt(Hz)\n";

  plant_sim::Trace trace;
  if (o.pil_elf.empty() && o.serial_device.empty()) {
    trace = plant_sim::run_sil(o.spec);
  } else {
    // Processor in the loop: the same loop on the target, the plant here.
    const plant_sim::PilLink link = target_link(o.pil_elf, o.serial_device);
    plant_sim::PilResult pil = plant_sim::run_pil(o.spec, link);
    if (!pil.ok && pil.refused) throw UsageError(pil.error);
    if (!pil.ok) throw RunError(pil.error);
    trace = std::move(pil.trace);
  }

  const plant_sim::RunMetrics metrics = plant_sim::run_metrics(o.spec, trace);
  print_run_summary(report, metrics);
  if (!o.json_path.empty()) write_output("--json", o.json_path, run_json(o, metrics, trace));
  if (o.spec.supervised) plant_sim::print_supervision(report, trace);
  if (!o.csv_path.empty()) {
    std::ostringstream csv;
    plant_sim::write_csv(csv, trace);
    write_output("--csv", o.csv_path, csv.str());
  }
  if (!o.svg_path.empty()) write_output("--svg", o.svg_path, plant_sim::render_svg(run_figure(o, trace)));
  return 0;
}

}  // namespace aquaservo::aquasim
