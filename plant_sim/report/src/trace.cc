#include "aquaservo/plant_sim/trace.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/move_metrics.h"
#include "aquaservo/plant_sim/valve_activity.h"

namespace aquaservo::plant_sim {

Summary summarize(const Trace& trace, double start_m) {
  return summarize(trace, start_m, trace.rows.empty() ? start_m : trace.rows.back().r_m);
}

Summary summarize(const Trace& trace, double start_m, double target_m) {
  Summary s{};
  if (trace.rows.empty()) return s;
  const MoveMetrics m = move_metrics(trace, {0, trace.rows.size()}, start_m, target_m);
  s.settled = m.settled;
  s.settling_time_s = m.settled ? trace.rows[m.settle_row].t_s : NAN;
  s.overshoot_pct = m.overshoot_pct;
  s.final_error_m = m.final_error_m;
  s.max_following_error_m = m.peak_following_m;
  const double dt = core::kControlPeriodS;
  for (const TraceRow& row : trace.rows) {
    if (std::fabs(row.u_v) >= core::kSupplyLimitV * (1.0 - 1e-6)) s.saturation_time_s += dt;
    s.max_position_est_error_m = std::fmax(s.max_position_est_error_m, std::fabs(row.x[0] - row.xh[0]));
    const double ev = std::fabs(row.x[1] - row.xh[1]);
    s.max_velocity_est_error_mps = std::fmax(s.max_velocity_est_error_mps, ev);
    s.iae_velocity_est_m += ev * dt;
  }
  const ValveActivity a = valve_activity(trace, activity_window_start(trace, s));
  s.activity_from_s = a.from_s;
  s.u_std_v = a.u_std_v;
  s.u_peak_to_peak_v = a.u_peak_to_peak_v;
  s.valve_travel_v_per_s = a.travel_v_per_s;
  s.position_jitter_m = a.position_jitter_m;
  return s;
}

double max_tracking_error(const Trace& trace, double from_s, double to_s) {
  double m = 0.0;
  for (const TraceRow& r : trace.rows)
    if (r.t_s >= from_s && r.t_s < to_s) m = std::fmax(m, std::fabs(r.r_m - r.x[0]));
  return m;
}

double peak_to_peak(const Trace& trace, double from_s, double to_s) {
  double lo = INFINITY, hi = -INFINITY;
  for (const TraceRow& r : trace.rows)
    if (r.t_s >= from_s && r.t_s < to_s) {
      lo = std::fmin(lo, r.x[0]);
      hi = std::fmax(hi, r.x[0]);
    }
  return hi - lo;
}

namespace {

// Appends the shortest text that reads back as exactly v (std::to_chars).
// A firmware value (a float widened to double) is written as the shortest
// text of the float: "0.28", not "0.2800000011920929"; read back as float
// and widened it is the same double again.
char* put(char* at, char* end, double v, bool firmware_float) {
  const auto r = firmware_float ? std::to_chars(at, end, static_cast<float>(v))
                                : std::to_chars(at, end, v);
  return r.ptr;
}

}  // namespace

void write_csv(std::ostream& out, const Trace& trace) {
  out << (trace.reference_rates ? "t,r,y,x1,x2,x3,xh1,xh2,xh3,u,rv,ra\n"
                                 : "t,r,y,x1,x2,x3,xh1,xh2,xh3,u\n");
  char line[640];
  for (const TraceRow& w : trace.rows) {
    const double v[10] = {w.t_s, w.r_m, w.y_m, w.x[0], w.x[1], w.x[2], w.xh[0], w.xh[1], w.xh[2], w.u_v};
    char* at = line;
    for (int i = 0; i < 10; ++i) {
      if (i) *at++ = ',';
      at = put(at, line + sizeof line, v[i], kCsvFloatColumn[i]);
    }
    if (trace.reference_rates) {
      *at++ = ',';
      at = put(at, line + sizeof line, w.r_v, true);
      *at++ = ',';
      at = put(at, line + sizeof line, w.r_a, true);
    }
    *at++ = '\n';
    out.write(line, at - line);
  }
}

bool read_csv(std::istream& in, Trace& trace, std::string& why) {
  trace.rows.clear();
  std::string line;
  if (!std::getline(in, line) || line != "t,r,y,x1,x2,x3,xh1,xh2,xh3,u") {
    why = "line 1: expected the header t,r,y,x1,x2,x3,xh1,xh2,xh3,u (an aquasim run --csv file)";
    return false;
  }
  for (long n = 2; std::getline(in, line); ++n) {
    double v[10];
    const char* at = line.data();
    const char* end = line.data() + line.size();
    for (int c = 0; c < 10; ++c) {
      const char* stop = c < 9 ? static_cast<const char*>(std::memchr(at, ',', static_cast<std::size_t>(end - at))) : end;
      std::from_chars_result r{};
      if (stop != nullptr && kCsvFloatColumn[c]) {
        float f = 0;
        r = std::from_chars(at, stop, f);
        v[c] = static_cast<double>(f);
      } else if (stop != nullptr) {
        r = std::from_chars(at, stop, v[c]);
      }
      if (stop == nullptr || r.ec != std::errc{} || r.ptr != stop || !std::isfinite(v[c])) {
        why = "line " + std::to_string(n) + ": expected 10 finite numbers separated by commas";
        return false;
      }
      at = stop + 1;
    }
    TraceRow row{};
    row.t_s = v[0];
    row.r_m = v[1];
    row.y_m = v[2];
    for (int i = 0; i < 3; ++i) row.x[i] = v[3 + i], row.xh[i] = v[6 + i];
    row.u_v = v[9];
    trace.rows.push_back(row);
  }
  if (trace.rows.empty()) {
    why = "no data rows after the header";
    return false;
  }
  return true;
}

std::uint64_t command_hash(const Trace& trace) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const TraceRow& row : trace.rows) {
    unsigned char bytes[sizeof row.u_v];
    std::memcpy(bytes, &row.u_v, sizeof bytes);
    for (unsigned char b : bytes) {
      h ^= b;
      h *= 0x100000001b3ull;
    }
  }
  return h;
}

}  // namespace aquaservo::plant_sim
