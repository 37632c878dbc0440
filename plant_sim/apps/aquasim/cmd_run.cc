// `aquasim run`: one closed-loop scenario, summary on stdout, optional CSV
// and SVG written only after the run completed.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/figures.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/plant_sim/svg.h"
#include "commands.h"
#include "run_options.h"
#include "run_settings_json.h"
#include "target_flags.h"

namespace aquaservo::aquasim {

using namespace cli;

namespace {

std::string jnum(double v) { return std::isfinite(v) ? shortest(v) : std::string("null"); }

bool kalman_observer(const core::ControllerConfig& c) {
  return c.estimator == core::Estimator::kObserver && c.observer_gain == core::ObserverGain::kKalman;
}

// The settings and the summary figures of one run, one JSON object.
std::string run_json(const RunOptions& o, const plant_sim::Summary& s, const plant_sim::Trace& t) {
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(plant_sim::command_hash(t)));
  std::string j = "{\n" + run_settings_json(o);
  j += ",\n  \"summary\": {\"settled\": " + std::string(s.settled ? "true" : "false") +
       ", \"settling_time_s\": " + (s.settled ? jnum(s.settling_time_s) : std::string("null")) +
       ", \"overshoot_pct\": " + jnum(s.overshoot_pct) + ", \"saturation_time_s\": " + jnum(s.saturation_time_s) +
       ", \"final_error_m\": " + jnum(s.final_error_m) +
       ", \"max_position_est_error_m\": " + jnum(s.max_position_est_error_m) +
       ", \"max_velocity_est_error_mps\": " + jnum(s.max_velocity_est_error_mps) +
       ", \"iae_velocity_est_m\": " + jnum(s.iae_velocity_est_m) + ", \"activity_from_s\": " + jnum(s.activity_from_s) +
       ", \"u_std_v\": " + jnum(s.u_std_v) + ", \"u_peak_to_peak_v\": " + jnum(s.u_peak_to_peak_v) +
       ", \"valve_travel_v_per_s\": " + jnum(s.valve_travel_v_per_s) +
       ", \"position_jitter_m\": " + jnum(s.position_jitter_m) +
       ", \"max_following_error_m\": " + jnum(s.max_following_error_m) + "}";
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

  const plant_sim::StepTargets tg = plant_sim::run_targets(o.spec);
  const plant_sim::Summary summary = plant_sim::summarize(trace, tg.start_m);
  plant_sim::print_summary(report, summary);
  if (trace.reference_rates)
    report << "peak following error " << cli::shortest(summary.max_following_error_m) << " m\n";
  if (!o.json_path.empty()) write_output("--json", o.json_path, run_json(o, summary, trace));
  if (o.spec.supervised) plant_sim::print_supervision(report, trace);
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
    const plant_sim::SetpointKind kind = o.spec.setpoint.kind;
    const std::string what =
        kind == plant_sim::SetpointKind::kScenario
            ? std::string(o.spec.scenario == plant_sim::Scenario::kShort ? "Short" : "Long") + " trajectory"
        : kind == plant_sim::SetpointKind::kStep ? std::string("Step")
        : kind == plant_sim::SetpointKind::kMove ? std::string("S-curve move + feedforward")
        : kind == plant_sim::SetpointKind::kSine ? std::string("Sine")
                                                 : std::string("Recorded trajectory");
    const std::string title = what + " " + shortest(tg.start_m) + " -> " + shortest(tg.setpoint_m) +
                              " m\n" + run_settings(o);
    write_output("--svg", o.svg_path, plant_sim::render_svg(title, panels));
  }
  return 0;
}

}  // namespace aquaservo::aquasim
