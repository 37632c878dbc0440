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
#include "target_flags.h"

namespace aquaservo::aquasim {

using namespace cli;

namespace {


bool kalman_observer(const core::ControllerConfig& c) {
  return c.estimator == core::Estimator::kObserver && c.observer_gain == core::ObserverGain::kKalman;
}

// The sensor and observer-gain settings (issue 7), appended to "settings".
std::string sensor_json(const RunOptions& o) {
  const core::ControllerConfig& c = o.spec.controller;
  const plant_sim::ConverterOptions& v = o.spec.converters;
  const bool kalman = kalman_observer(c);
  const bool analog = v.sensor == plant_sim::PositionSensor::kAnalog;
  const bool ssi = v.sensor == plant_sim::PositionSensor::kSsi;
  const std::string null = "null";
  return ", \"sensor\": \"" + std::string(sensor_name(v.sensor)) + "\", \"oversampling\": " +
         (analog ? std::to_string(v.oversampling) : null) + ", \"adc_noise_lsb\": " +
         (analog ? shortest(v.adc_noise_lsb) : null) + ", \"ssi_bits\": " +
         (ssi ? std::to_string(v.ssi_frame_bits) : null) + ", \"ssi_code\": " +
         (ssi ? std::string(v.ssi_gray ? "\"gray\"" : "\"binary\"") : null) + ", \"ssi_resolution_m\": " +
         (ssi ? shortest(v.ssi_resolution_m) : null) + ", \"ssi_latency_us\": " +
         (ssi ? shortest(v.ssi_latency_us) : null) + ", \"observer\": \"" +
         observer_gain_name(c.observer_gain) + "\", \"design_noise_std_m\": " +
         (kalman ? shortest(c.design_noise_std_m) : null) + ", \"design_resolution_m\": " +
         (kalman ? shortest(c.design_resolution_m) : null) + ", \"disturbance_v_rt_hz\": " +
         (kalman ? shortest(c.disturbance_v_rt_hz) : null);
}

// The "summary" object: the run's metrics by its kind (run_metrics.h).
std::string summary_json(const plant_sim::RunMetrics& m) { return plant_sim::run_metrics_json(m); }

// The summary lines: the run's metrics by its kind.
void print_run_summary(std::ostream& report, const plant_sim::RunMetrics& m) { plant_sim::print_run_metrics(report, m); }

// The settings and the summary figures of one run, one JSON object.
std::string run_json(const RunOptions& o, const plant_sim::RunMetrics& m, const plant_sim::Trace& t) {
  const core::ControllerConfig& c = o.spec.controller;
  const plant_sim::ConverterOptions& v = o.spec.converters;
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(plant_sim::command_hash(t)));
  static const char* const kKinds[] = {"scenario", "step", "move", "sine", "trajectory"};
  const plant_sim::SetpointKind kind = o.spec.setpoint.kind;
  const plant_sim::StepTargets tg = plant_sim::run_targets(o.spec);
  std::string j = "{\n  \"scenario\": ";
  j += kind != plant_sim::SetpointKind::kScenario ? std::string("null")
       : o.spec.scenario == plant_sim::Scenario::kShort ? std::string("\"short\"") : std::string("\"long\"");
  j += ",\n  \"setpoint\": {\"kind\": \"" + std::string(kKinds[static_cast<int>(kind)]) +
       "\", \"start_m\": " + shortest(tg.start_m) + ", \"target_m\": " + shortest(tg.setpoint_m) + "}";
  j += ",\n  \"settings\": {\"estimator\": \"" + std::string(estimator_name(c.estimator)) +
       "\", \"design\": \"" + (c.design == core::Design::kPaper ? "paper" : "discrete") +
       "\", \"kp_v_per_m\": " + shortest(c.kp_v_per_m) + ", \"pf_rad_s\": " + shortest(c.pf_rad_s) +
       ", \"observer_x0_m\": " + (c.observer_x0_given ? shortest(c.observer_x0_m) : std::string("null")) +
       ", \"wn_scale\": " + shortest(o.spec.scales.wn) + ", \"kqa_scale\": " + shortest(o.spec.scales.kqa) +
       ", \"delta_scale\": " + shortest(o.spec.scales.delta) + ", \"duration_s\": " + shortest(o.duration_s) +
       ", \"adc_bits\": " + std::to_string(v.adc_bits) + ", \"dac_bits\": " + std::to_string(v.dac_bits) +
       ", \"noise_std_m\": " + shortest(v.noise_std_m) + ", \"seed\": " + std::to_string(v.seed) +
       ", \"target\": \"" + (!o.pil_elf.empty() ? "qemu" : !o.serial_device.empty() ? "serial" : "sil") + "\"" +
       sensor_json(o) + "}";
  j += ",\n  \"summary\": " + summary_json(m);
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

  const plant_sim::StepTargets tg = plant_sim::run_targets(o.spec);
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
