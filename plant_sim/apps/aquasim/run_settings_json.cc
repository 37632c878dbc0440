#include "run_settings_json.h"

#include <cstdio>

#include "aquaservo/cli/numbers.h"
#include "aquaservo/plant_sim/fault_spec.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "sensor_options.h"

namespace aquaservo::aquasim {
namespace {

using cli::shortest;

const std::string kNull = "null";

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char u[8];
      std::snprintf(u, sizeof u, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      q += u;
      continue;
    }
    q += c;
  }
  return q + "\"";
}

std::string hex64(std::uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "\"%016llx\"", static_cast<unsigned long long>(v));
  return b;
}

// The sensor and observer-gain settings (issue 7).
std::string sensor_json(const RunOptions& o) {
  const core::ControllerConfig& c = o.spec.controller;
  const plant_sim::ConverterOptions& v = o.spec.converters;
  const bool kalman = c.estimator == core::Estimator::kObserver && c.observer_gain == core::ObserverGain::kKalman;
  const bool analog = v.sensor == plant_sim::PositionSensor::kAnalog;
  const bool ssi = v.sensor == plant_sim::PositionSensor::kSsi;
  return ", \"sensor\": \"" + std::string(sensor_name(v.sensor)) + "\", \"oversampling\": " +
         (analog ? std::to_string(v.oversampling) : kNull) + ", \"adc_noise_lsb\": " +
         (analog ? shortest(v.adc_noise_lsb) : kNull) + ", \"ssi_bits\": " +
         (ssi ? std::to_string(v.ssi_frame_bits) : kNull) + ", \"ssi_code\": " +
         (ssi ? std::string(v.ssi_gray ? "\"gray\"" : "\"binary\"") : kNull) + ", \"ssi_resolution_m\": " +
         (ssi ? shortest(v.ssi_resolution_m) : kNull) + ", \"ssi_latency_us\": " +
         (ssi ? shortest(v.ssi_latency_us) : kNull) + ", \"observer\": \"" +
         observer_gain_name(c.observer_gain) + "\", \"design_noise_std_m\": " +
         (kalman ? shortest(c.design_noise_std_m) : kNull) + ", \"design_resolution_m\": " +
         (kalman ? shortest(c.design_resolution_m) : kNull) + ", \"disturbance_v_rt_hz\": " +
         (kalman ? shortest(c.disturbance_v_rt_hz) : kNull);
}

// The setpoint source and every parameter it was given.
std::string setpoint_json(const RunOptions& o) {
  static const char* const kKinds[] = {"scenario", "step", "move", "sine", "trajectory"};
  const plant_sim::SetpointSpec& s = o.spec.setpoint;
  const plant_sim::StepTargets tg = plant_sim::run_targets(o.spec);
  std::string j = "{\"kind\": \"" + std::string(kKinds[static_cast<int>(s.kind)]) +
                  "\", \"start_m\": " + shortest(tg.start_m) + ", \"target_m\": " + shortest(tg.setpoint_m);
  if (s.kind == plant_sim::SetpointKind::kMove) {
    j += ", \"profile\": \"s-curve\", \"max_velocity_mps\": " + shortest(s.limits.velocity_mps) +
         ", \"max_accel_mps2\": " + shortest(s.limits.accel_mps2) +
         ", \"max_jerk_mps3\": " + shortest(s.limits.jerk_mps3) + ", \"then\": [";
    for (std::size_t i = 0; i < o.then.size(); ++i)
      j += std::string(i ? ", " : "") + "{\"t_s\": " + shortest(o.then[i].first) +
           ", \"target_m\": " + shortest(o.then[i].second) + "}";
    j += "]";
  }
  if (s.kind == plant_sim::SetpointKind::kStep) j += ", \"profile\": \"step\"";
  if (s.kind == plant_sim::SetpointKind::kSine)
    j += ", \"amplitude_m\": " + shortest(s.sine_amplitude_m) + ", \"freq_hz\": " + shortest(s.sine_freq_hz);
  if (s.kind == plant_sim::SetpointKind::kTrajectory)
    j += ", \"file\": " + quoted(o.trajectory_path) + ", \"points\": " + std::to_string(s.trajectory.size()) +
         ", \"first_t_s\": " + shortest(s.trajectory.front().t_s) +
         ", \"last_t_s\": " + shortest(s.trajectory.back().t_s);
  return j + "}";
}

std::string faults_json(const RunOptions& o) {
  std::string j = "[";
  for (std::size_t i = 0; i < o.spec.faults.size(); ++i) {
    const plant_sim::FaultSpec& f = o.spec.faults[i];
    j += std::string(i ? ", " : "") + "{\"kind\": \"" + std::string(plant_sim::fault_name(f.kind)) +
         "\", \"t_s\": " + shortest(f.t_s) + ", \"param\": " + shortest(f.param) + "}";
  }
  return j + "]";
}

// --arithmetic as given on the command line.
const char* arithmetic_name(plant_sim::Arithmetic a) {
  switch (a) {
    case plant_sim::Arithmetic::kFixed: return "fixed";
    case plant_sim::Arithmetic::kDouble: return "double";
    case plant_sim::Arithmetic::kFloat: break;
  }
  return "float";
}

}  // namespace

std::string run_settings_json(const RunOptions& o) {
  const core::ControllerConfig& c = o.spec.controller;
  const plant_sim::ConverterOptions& v = o.spec.converters;
  const plant_sim::SetpointKind kind = o.spec.setpoint.kind;
  const bool nonlinear = o.spec.plant == plant_sim::PlantKind::kNonlinear;
  std::string j = "  \"scenario\": ";
  j += kind != plant_sim::SetpointKind::kScenario ? kNull
       : o.spec.scenario == plant_sim::Scenario::kShort ? std::string("\"short\"") : std::string("\"long\"");
  j += ",\n  \"setpoint\": " + setpoint_json(o);
  const ParamFlags& p = o.params;
  const std::string params_file =
      p.file.empty() ? kNull
                     : "{\"path\": " + quoted(p.file) + ", \"bytes\": " + std::to_string(p.file_bytes) +
                           ", \"fnv1a64\": " + hex64(p.file_fnv1a64) + "}";
  j += ",\n  \"settings\": {\"params_file\": " + params_file +
       ", \"plant\": \"" + (nonlinear ? "nonlinear" : "linear") + "\", \"plant_from\": \"" +
       (p.file.empty() ? (nonlinear ? "nonlinear defaults" : "the paper's model") : "params file") +
       "\", \"estimator\": \"" + std::string(estimator_name(c.estimator)) +
       "\", \"design\": \"" + (c.design == core::Design::kPaper ? "paper" : "discrete") +
       "\", \"kp_v_per_m\": " + shortest(c.kp_v_per_m) + ", \"pf_rad_s\": " + shortest(c.pf_rad_s) +
       ", \"observer_x0_m\": " + (c.observer_x0_given ? shortest(c.observer_x0_m) : kNull) +
       ", \"wn_scale\": " + shortest(o.spec.scales.wn) + ", \"kqa_scale\": " + shortest(o.spec.scales.kqa) +
       ", \"delta_scale\": " + shortest(o.spec.scales.delta) + ", \"duration_s\": " + shortest(o.duration_s) +
       ", \"ticks\": " + std::to_string(o.spec.ticks) +
       ", \"adc_bits\": " + std::to_string(v.adc_bits) + ", \"dac_bits\": " + std::to_string(v.dac_bits) +
       ", \"noise_std_m\": " + shortest(v.noise_std_m) + ", \"seed\": " + std::to_string(v.seed) +
       ", \"supervised\": " + (o.spec.supervised ? "true" : "false") + ", \"faults\": " + faults_json(o) +
       ", \"fault_seed\": " + std::to_string(o.spec.fault_seed) +
       ", \"allow_unstable\": " + (o.allow_unstable ? "true" : "false") +
       ", \"loop_stable\": " + (o.unstable_radius > 0.0 ? "false" : "true") +
       ", \"unstable_largest_eigenvalue\": " + (o.unstable_radius > 0.0 ? shortest(o.unstable_radius) : kNull) +
       ", \"target\": \"" + (!o.pil_elf.empty() ? "qemu" : !o.serial_device.empty() ? "serial" : "sil") + "\"" +
       ", \"target_path\": " + (!o.pil_elf.empty() ? quoted(o.pil_elf) : !o.serial_device.empty() ? quoted(o.serial_device) : kNull) +
       ", \"arithmetic\": \"" + arithmetic_name(o.spec.arithmetic) + "\"" +
       sensor_json(o) + "}";
  return j;
}

}  // namespace aquaservo::aquasim
