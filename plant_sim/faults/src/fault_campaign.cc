#include "aquaservo/plant_sim/fault_campaign.h"

#include <cmath>
#include <iomanip>
#include <string>

#include "aquaservo/plant_sim/noise.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/innovation_bound.h"

namespace aquaservo::plant_sim {

namespace {

// Valve command above which a jam or a reversed valve has an effect the
// monitors can see: 5x the +-0.4 V the loop commands at rest with the
// campaign's 2 um sensor noise.
constexpr double kObservableCommandV = 2.0;

// Travel of the true piston after which a fault has had an effect (a
// stuck reading that far wrong), metres.
constexpr double kObservableTravelM = 1.0e-4;

const char* scenario_name(Scenario s) { return s == Scenario::kShort ? "short" : "long"; }

}  // namespace

const char* fault_code_name(std::uint8_t code) {
  static constexpr const char* kNames[] = {
      "none",          "position-range", "position-live-zero", "position-ssi-error", "rates-invalid",
      "sensor-frozen", "innovation",     "following-error",    "stroke-limit",       "dac-readback",
      "enable-readback", "overrun",      "missed-ticks",       "link-timeout",       "valve-direction"};
  // The boot entries a board records first after a reset (fault_code.h).
  static constexpr const char* kBootNames[] = {"watchdog-reset", "brown-out-reset", "power-on-reset",
                                               "pin-or-software-reset", "backup-clock"};
  static_assert(std::size(kBootNames) == supervisor::kBootBackupClock - supervisor::kResetWatchdog + 1);
  if (supervisor::is_reset_code(code)) return kBootNames[code - supervisor::kResetWatchdog];
  return code < std::size(kNames) ? kNames[code] : "?";
}

void print_supervision(std::ostream& out, const Trace& trace) {
  out << "supervisor:";
  int taken = 0;
  for (std::size_t k = 0; k < trace.rows.size(); ++k) {
    if (trace.rows[k].fault_taken == 0) continue;
    out << (taken++ ? ", " : " ") << fault_code_name(trace.rows[k].fault_taken) << " at tick " << k;
  }
  if (taken == 0) out << " no fault";
  out << "; state at the end "
      << device_state_name(trace.rows.empty() ? 0 : trace.rows.back().state) << "\n";
}

std::string supervision_json(const Trace& trace) {
  std::string j = "{\"faults\": [";
  int taken = 0;
  for (std::size_t k = 0; k < trace.rows.size(); ++k) {
    const std::uint8_t c = trace.rows[k].fault_taken;
    if (c == 0) continue;
    j += std::string(taken++ ? ", " : "") + "{\"tick\": " + std::to_string(k) + ", \"code\": " + std::to_string(c) +
         ", \"name\": \"" + fault_code_name(c) + "\"}";
  }
  j += "], \"final_state\": \"";
  j += device_state_name(trace.rows.empty() ? 0 : trace.rows.back().state);
  return j + "\"}";
}

const char* device_state_name(std::uint8_t s) {
  switch (static_cast<supervisor::DeviceState>(s)) {
    case supervisor::DeviceState::kInit: return "INIT";
    case supervisor::DeviceState::kDisabled: return "DISABLED";
    case supervisor::DeviceState::kHold: return "HOLD";
    case supervisor::DeviceState::kActive: return "ACTIVE";
    case supervisor::DeviceState::kFaultDisabled: return "FAULT_DISABLED";
    case supervisor::DeviceState::kFaultHold: return "FAULT_HOLD";
    case supervisor::DeviceState::kFaultReaction: return "FAULT_REACTION";
  }
  return "?";
}

supervisor::SupervisorConfig supervisor_config_for(const core::ControllerConfig& controller, double noise_m) {
  supervisor::SupervisorConfig c = supervisor::default_config();
  // The declared noise: the run's, never below the default assumption.
  c.sensor_noise_m = static_cast<float>(noise_m) > supervisor::kDeclaredNoiseM ? static_cast<float>(noise_m)
                                                                             : supervisor::kDeclaredNoiseM;
  c.innovation_sigma_m = static_cast<float>(
      supervisor::innovation_sigma_for(controller, noise_m, supervisor::kInnovationModelFloorM,
                                       supervisor::kKalmanInnovationModelFloorM));
  return c;
}

double declared_noise_m(const ConverterOptions& sensor) {
  // The sensor's noise with its resolution's quantisation (q / sqrt(12)).
  // An analog input without converter noise moves in whole conversions,
  // however many are summed; with at least half an LSB of converter noise
  // the sum is dithered and its step is q / sqrt(conversions).
  double q_m = design_resolution_m(sensor);
  const double n_m = design_noise_std_m(sensor);
  if (sensor.sensor == PositionSensor::kAnalog && sensor.adc_noise_lsb >= 0.5)
    q_m /= std::sqrt(static_cast<double>(sensor.oversampling));
  return std::sqrt(n_m * n_m + q_m * q_m / 12.0);
}

supervisor::SupervisorConfig supervisor_config_for(const core::ControllerConfig& controller,
                                                   const ConverterOptions& sensor) {
  return supervisor_config_for(controller, declared_noise_m(sensor));
}

RunSpec campaign_spec(FaultKind k, Scenario s, double t_s) {
  RunSpec spec{};
  spec.scenario = s;
  spec.supervised = true;
  spec.converters.noise_std_m = kCampaignNoiseM;
  spec.converters.seed = 1;
  spec.supervisor = supervisor_config_for(spec.controller, kCampaignNoiseM);
  spec.faults = {FaultSpec{k, t_s, default_param(k)}};
  spec.ticks = kCampaignTicks;
  spec.return_tick = kCampaignReturnTick;
  return spec;
}

FaultOutcome evaluate_fault_run(const RunSpec& spec, const Trace& trace) {
  const FaultSpec& f = spec.faults.at(0);
  FaultOutcome o{};
  o.kind = f.kind;
  o.scenario = spec.scenario;
  o.t_s = f.t_s;
  o.inject_tick = f.tick();
  o.observable_tick = o.inject_tick;
  o.latency_ticks = -1;
  o.inside_stroke = true;
  const auto& rows = trace.rows;
  const auto at = [&rows](std::int64_t k) -> const TraceRow& {
    return rows.at(static_cast<std::size_t>(k < 0 ? 0 : k));
  };
  const double x_inject = at(o.inject_tick).x[0];
  if (f.kind == FaultKind::kValveStuck) {
    // The DAC holds the code of the tick before: nothing differs until the
    // loop writes another code (a saturated command writes the same one).
    const std::int32_t frozen = at(o.inject_tick - 1).valve_code;
    std::int64_t k = o.inject_tick;
    while (k < static_cast<std::int64_t>(rows.size()) && at(k).valve_code == frozen) ++k;
    o.observable_tick = k;
  } else if (f.kind == FaultKind::kLoadJam || f.kind == FaultKind::kValveSign || f.kind == FaultKind::kStuck) {
    // A jam, a reversed valve or a frozen reading changes nothing while
    // the loop asks the valve for (almost) nothing: observable from the
    // first tick the command reaches kObservableCommandV (the step itself,
    // the return move, or a noise-driven oscillation that has grown) or
    // the true piston has moved kObservableTravelM since the injection
    // (a reversed valve's runaway, a stuck reading now that far wrong).
    std::int64_t k = o.inject_tick;
    while (k < static_cast<std::int64_t>(rows.size()) && std::fabs(at(k).u_v) < kObservableCommandV &&
           std::fabs(at(k).x[0] - x_inject) < kObservableTravelM)
      ++k;
    o.observable_tick = k;
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const TraceRow& r = rows[k];
    const auto tick = static_cast<std::int64_t>(k);
    if (r.x[0] < 0.0 || r.x[0] > 0.5) o.inside_stroke = false;
    if (tick >= o.inject_tick) {
      const double e = std::fabs(r.x[0] - x_inject);
      if (e > o.max_excursion_m) o.max_excursion_m = e;
    }
    if (r.fault_taken != 0) {
      if (tick < o.inject_tick) {
        o.early_alarm = true;
      } else if (!o.detected) {
        o.detected = true;
        o.latency_ticks = tick - (tick >= o.observable_tick ? o.observable_tick : o.inject_tick);
        o.fault_code = r.fault_taken;
        const auto code = static_cast<supervisor::FaultCode>(r.fault_taken);
        o.reaction = static_cast<std::uint8_t>(
            spec.supervisor.monitors[static_cast<std::size_t>(supervisor::monitor_of(code))].reaction);
      }
    }
  }
  o.final_state = rows.empty() ? 0 : rows.back().state;
  return o;
}

std::vector<FaultOutcome> run_fault_campaign() {
  std::vector<FaultOutcome> out;
  for (FaultKind k : kAllFaultKinds)
    for (Scenario s : {Scenario::kShort, Scenario::kLong})
      for (double t : kCampaignTimesS) {
        const RunSpec spec = campaign_spec(k, s, t);
        out.push_back(evaluate_fault_run(spec, run_sil(spec)));
      }
  return out;
}

void write_campaign_markdown(std::ostream& out, const std::vector<FaultOutcome>& r) {
  out << "| fault | step | injected s | observable after ticks | detected | latency ticks | fault code | reaction | "
         "state reached | max excursion mm | inside stroke |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const FaultOutcome& o : r) {
    out << "| " << fault_name(o.kind) << " | " << scenario_name(o.scenario) << " | " << o.t_s
        << " | " << (o.observable_tick - o.inject_tick) << " | " << (o.detected ? "yes" : "**no**") << " | " << o.latency_ticks << " | "
        << int(o.fault_code) << " | " << (o.reaction == 0 ? "HOLD" : "DISABLE") << " | "
        << device_state_name(o.final_state) << " | " << std::fixed << std::setprecision(3)
        << o.max_excursion_m * 1e3 << std::defaultfloat << " | "
        << (o.inside_stroke ? "yes" : "**no**") << " |\n";
  }
}

void write_campaign_json(std::ostream& out, const std::vector<FaultOutcome>& r) {
  out << "{\n  \"noise_std_m\": " << kCampaignNoiseM << ",\n  \"runs\": [\n";
  for (std::size_t i = 0; i < r.size(); ++i) {
    const FaultOutcome& o = r[i];
    out << "    {\"fault\": \"" << fault_name(o.kind) << "\", \"step\": \""
        << scenario_name(o.scenario) << "\", \"t_s\": " << o.t_s
        << ", \"inject_tick\": " << o.inject_tick << ", \"observable_tick\": " << o.observable_tick
        << ", \"detected\": " << (o.detected ? "true" : "false")
        << ", \"latency_ticks\": " << o.latency_ticks << ", \"fault_code\": " << int(o.fault_code)
        << ", \"reaction\": \"" << (o.reaction == 0 ? "hold" : "disable") << "\""
        << ", \"state\": \"" << device_state_name(o.final_state) << "\""
        << ", \"false_alarm_before\": " << (o.early_alarm ? "true" : "false")
        << ", \"max_excursion_m\": " << std::setprecision(9) << o.max_excursion_m
        << std::defaultfloat << ", \"inside_stroke\": " << (o.inside_stroke ? "true" : "false")
        << "}" << (i + 1 < r.size() ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
}

int draw_index(GaussianNoise& draw, int n) {
  const int i = static_cast<int>(draw.uniform() * n);
  return i < n ? i : n - 1;
}

RunSpec false_alarm_spec(std::uint64_t seed) {
  GaussianNoise draw(seed);
  RunSpec spec{};
  spec.scenario = draw.uniform() < 0.5 ? Scenario::kShort : Scenario::kLong;
  spec.scales.wn = 0.8 + 0.4 * draw.uniform();
  spec.scales.kqa = 0.8 + 0.4 * draw.uniform();
  spec.scales.delta = 0.5 + 1.0 * draw.uniform();
  const double noise_m = 10.0e-6 * draw.uniform();
  spec.converters.noise_std_m = noise_m;
  spec.converters.seed = seed;
  spec.supervised = true;
  spec.supervisor = supervisor_config_for(spec.controller, noise_m);
  spec.ticks = 600;
  return spec;
}

FalseAlarmSummary run_false_alarm_sweep(std::uint64_t first, std::uint64_t n,
                                        const std::function<void(std::uint64_t)>& progress) {
  return run_false_alarm_sweep(first, n, progress, false_alarm_spec);
}

FalseAlarmSummary run_false_alarm_sweep(std::uint64_t first, std::uint64_t n,
                                        const std::function<void(std::uint64_t)>& progress,
                                        const std::function<RunSpec(std::uint64_t)>& spec_of) {
  FalseAlarmSummary s{};
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t seed = first + i;
    const RunSpec spec = spec_of(seed);
    // What the host refuses before the run (aquasim run: the declared
    // noise beyond what can be supervised) is no false alarm: counted apart.
    if (supervisor::validate(spec.supervisor).error != supervisor::SupervisorConfigError::kOk) {
      ++s.refused;
      ++s.runs;
      if (progress) progress(i);
      continue;
    }
    const Trace t = run_sil(spec);
    for (const TraceRow& r : t.rows) {
      if (r.fault_taken == 0) continue;
      if (s.alarms == 0) {
        s.first_alarm_seed = seed;
        s.first_alarm_code = r.fault_taken;
      }
      ++s.alarms;
      break;
    }
    ++s.runs;
    if (progress) progress(i);
  }
  return s;
}

}  // namespace aquaservo::plant_sim
