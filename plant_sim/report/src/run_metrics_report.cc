// The text and JSON forms of RunMetrics. Text: fixed small numbers of
// digits (times %.4f s, errors %.3e m, positions %.6g m). JSON: the
// shortest text that round-trips the value's type (std::to_chars); a
// value that is exactly a float as the float's shortest text.
#include <charconv>
#include <cmath>
#include <cstdio>

#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/run_metrics.h"

namespace aquaservo::plant_sim {

namespace {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// The shortest text of the value's own type, as cli::shortest(): a value
// that is exactly a float (a firmware value widened, a target sent as
// float) prints as the float ("0.03", not "0.030000001192092896").
std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  const float f = static_cast<float>(v);
  if (static_cast<double>(f) == v) return std::string(buf, std::to_chars(buf, buf + sizeof buf, f).ptr);
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

std::string jbool(bool b) { return b ? "true" : "false"; }

std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

const char* kind_name(RunKind k) {
  return k == RunKind::kMove ? "move" : k == RunKind::kTracking ? "tracking" : "fault";
}

// One move's line; `cut` says why it ended before the run did (a
// re-target, the fault), empty for the run's last move.
void print_move(std::ostream& out, const MoveMetrics& v, const std::string& label, bool profiled,
                const char* cut) {
  out << label << fmt("%.6g", v.start_m) << " -> " << fmt("%.6g", v.target_m) << " m from "
      << fmt("%.4f", v.from_s) << " s: settling(2%)="
      << (v.settled ? fmt("%.4f", v.move_time_s) + " s"
                    : std::string(*cut != 0 ? "none before " : "not settled") + cut)
      << " band=" << fmt("%.1e", v.band_m) << " m overshoot=" << fmt("%.3f", v.overshoot_pct)
      << " % error_at_end=" << fmt("%.3e", v.final_error_m) << " m";
  if (profiled)
    out << " following_error peak=" << fmt("%.3e", v.peak_following_m) << " m rms=" << fmt("%.3e", v.rms_following_m)
        << " m";
  out << "\n";
}

std::string move_json(const MoveMetrics& v) {
  return "{\"from_s\": " + jnum(v.from_s) + ", \"to_s\": " + jnum(v.to_s) + ", \"start_m\": " + jnum(v.start_m) +
         ", \"target_m\": " + jnum(v.target_m) + ", \"band_m\": " + jnum(v.band_m) +
         ", \"settled\": " + jbool(v.settled) + ", \"move_time_s\": " + jnum(v.move_time_s) +
         ", \"overshoot_pct\": " + jnum(v.overshoot_pct) + ", \"error_at_end_m\": " + jnum(v.final_error_m) +
         ", \"peak_following_error_m\": " + jnum(v.peak_following_m) +
         ", \"rms_following_error_m\": " + jnum(v.rms_following_m) + "}";
}

}  // namespace

void print_run_metrics(std::ostream& out, const RunMetrics& m) {
  const std::size_t n = m.moves.size();
  for (std::size_t i = 0; i < n; ++i) {
    std::string label = m.kind == RunKind::kFault ? "before the fault, move " : "move ";
    if (n > 1) label += std::to_string(i + 1) + "/" + std::to_string(n) + " ";
    const char* cut = m.kind == RunKind::kFault ? "the fault" : i + 1 < n ? "the re-target" : "";
    print_move(out, m.moves[i], label, m.profiled, cut);
  }
  if (m.kind == RunKind::kTracking) {
    if (m.sine.freq_hz > 0.0) {
      out << "sine " << fmt("%.6g", m.sine.freq_hz) << " Hz";
      if (m.sine.valid)
        out << ", " << fmt("%.0f", m.sine.periods) << " whole periods after the first " << fmt("%.0f", m.sine.skipped_periods)
            << ": amplitude_ratio="
            << fmt("%.6f", m.sine.amplitude_ratio) << " phase_lag=" << fmt("%.4f", m.sine.phase_lag_deg) << " deg";
      out << "\n";
    }
    out << (m.sine.freq_hz > 0.0 ? "sine" : "trajectory") << " tracking";
    if (m.tracking.rows == 0)
      out << ": nothing left after the start-up cut\n";
    else
      out << " from " << fmt("%.4f", m.tracking.from_s) << " s: error rms=" << fmt("%.3e", m.tracking.rms_error_m)
          << " m peak=" << fmt("%.3e", m.tracking.peak_error_m) << " m\n";
  }
  if (m.kind == RunKind::kFault) {
    const FaultMetrics& f = m.fault;
    out << "fault " << f.fault << " injected at " << fmt("%.4f", f.inject_s) << " s: ";
    if (f.detected)
      out << "detected at " << fmt("%.4f", f.detect_s) << " s (latency " << fmt("%.4f", f.latency_s) << " s) as "
          << fault_code_name(f.fault_code) << ", reaction " << (f.reaction_hold ? "HOLD" : "DISABLE") << ", ";
    else
      out << "not detected, ";
    out << "state reached " << device_state_name(f.final_state) << "; axis " << (f.at_rest ? "at rest" : "still moving")
        << " at " << fmt("%.6g", f.rest_position_m) << " m, " << fmt("%.3e", f.rest_error_m) << " m from the target";
    if (f.detected) out << "; travel after detection " << fmt("%.3e", f.travel_after_detection_m) << " m";
    out << "\n";
  }
  out << "final_error=" << fmt("%.3e", m.final_error_m) << " m (target " << fmt("%.6g", m.target_m)
      << " m) saturation=" << fmt("%.4f", m.saturation_time_s) << " s (command at its " << fmt("%.4g", m.valve_limit_v)
      << " V limit) est_error";
  if (std::isnan(m.est_from_s))
    out << "=none (the estimator never ran)";
  else
    out << "(from " << fmt("%.4f", m.est_from_s) << " s)=" << fmt("%.3e", m.max_position_est_error_m) << " m, "
        << fmt("%.3e", m.max_velocity_est_error_mps) << " m/s";
  if (m.activity_valid)
    out << " | after " << fmt("%.4f", m.activity.from_s) << " s: u_std=" << fmt("%.3e", m.activity.u_std_v)
        << " V u_pp=" << fmt("%.3e", m.activity.u_peak_to_peak_v) << " V valve_travel="
        << fmt("%.3e", m.activity.travel_v_per_s) << " V/s position_jitter=" << fmt("%.3e", m.activity.position_jitter_m)
        << " m";
  out << "\n";
  for (const std::string& w : m.warnings) out << "warning: " << w << "\n";
}

std::string run_metrics_json(const RunMetrics& m) {
  const bool move = m.kind == RunKind::kMove;
  const MoveMetrics* last = m.moves.empty() ? nullptr : &m.moves.back();
  double peak_following = NAN;
  for (const MoveMetrics& v : m.moves) peak_following = std::isnan(peak_following) ? v.peak_following_m
                                                                                   : std::fmax(peak_following, v.peak_following_m);
  const ValveActivity& a = m.activity;
  const std::string null = "null";
  std::string j = "{\"kind\": \"" + std::string(kind_name(m.kind)) + "\", \"target_m\": " + jnum(m.target_m) +
                  ", \"final_error_m\": " + jnum(m.final_error_m);
  // The last move's figures at the top level (null where they do not apply).
  j += ", \"settled\": " + (move ? jbool(m.settled) : null) +
       ", \"settling_time_s\": " + (move && last->settled ? jnum(last->move_time_s) : null) +
       ", \"band_m\": " + (move ? jnum(last->band_m) : null) +
       ", \"overshoot_pct\": " + (move ? jnum(last->overshoot_pct) : null) +
       ", \"max_following_error_m\": " + (move ? jnum(peak_following) : null);
  j += ", \"moves\": [";
  for (std::size_t i = 0; i < m.moves.size(); ++i) j += (i ? ", " : "") + move_json(m.moves[i]);
  j += "], \"saturation_time_s\": " + jnum(m.saturation_time_s) + ", \"valve_limit_v\": " + jnum(m.valve_limit_v) +
       ", \"estimator_from_s\": " + jnum(m.est_from_s) +
       ", \"max_position_est_error_m\": " + jnum(m.max_position_est_error_m) +
       ", \"max_velocity_est_error_mps\": " + jnum(m.max_velocity_est_error_mps) +
       ", \"iae_velocity_est_m\": " + jnum(m.iae_velocity_est_m);
  const bool act = m.activity_valid;
  j += ", \"activity_from_s\": " + (act ? jnum(a.from_s) : null) + ", \"u_std_v\": " + (act ? jnum(a.u_std_v) : null) +
       ", \"u_peak_to_peak_v\": " + (act ? jnum(a.u_peak_to_peak_v) : null) +
       ", \"valve_travel_v_per_s\": " + (act ? jnum(a.travel_v_per_s) : null) +
       ", \"position_jitter_m\": " + (act ? jnum(a.position_jitter_m) : null);
  j += ", \"tracking\": ";
  j += m.kind == RunKind::kTracking && m.tracking.rows > 0
           ? "{\"from_s\": " + jnum(m.tracking.from_s) + ", \"to_s\": " + jnum(m.tracking.to_s) +
                 ", \"rms_error_m\": " + jnum(m.tracking.rms_error_m) + ", \"peak_error_m\": " +
                 jnum(m.tracking.peak_error_m) + "}"
           : null;
  j += ", \"sine\": ";
  j += m.sine.freq_hz > 0.0 ? "{\"freq_hz\": " + jnum(m.sine.freq_hz) + ", \"skipped_periods\": " +
                                  jnum(m.sine.skipped_periods) + ", \"periods\": " + jnum(m.sine.periods) +
                                  ", \"amplitude_ratio\": " + jnum(m.sine.amplitude_ratio) +
                                  ", \"phase_lag_deg\": " + jnum(m.sine.phase_lag_deg) + "}"
                            : null;
  j += ", \"fault\": ";
  if (m.kind == RunKind::kFault) {
    const FaultMetrics& f = m.fault;
    j += "{\"fault\": " + jstr(f.fault) + ", \"inject_s\": " + jnum(f.inject_s) + ", \"detected\": " +
         jbool(f.detected) + ", \"detect_s\": " + jnum(f.detect_s) + ", \"latency_s\": " + jnum(f.latency_s) +
         ", \"fault_code\": " + (f.detected ? jstr(fault_code_name(f.fault_code)) : null) +
         ", \"reaction\": " + (f.detected ? jstr(f.reaction_hold ? "hold" : "disable") : null) +
         ", \"state\": " + jstr(device_state_name(f.final_state)) + ", \"rest_position_m\": " +
         jnum(f.rest_position_m) + ", \"at_rest\": " + jbool(f.at_rest) + ", \"rest_error_m\": " +
         jnum(f.rest_error_m) + ", \"travel_after_detection_m\": " + jnum(f.travel_after_detection_m) + "}";
  } else {
    j += null;
  }
  j += ", \"warnings\": [";
  for (std::size_t i = 0; i < m.warnings.size(); ++i) j += (i ? ", " : "") + jstr(m.warnings[i]);
  return j + "]}";
}

}  // namespace aquaservo::plant_sim
