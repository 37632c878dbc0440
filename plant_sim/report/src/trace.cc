#include "aquaservo/plant_sim/trace.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/valve_activity.h"

namespace aquaservo::plant_sim {

Summary summarize(const Trace& trace, double start_m) {
  Summary s{};
  if (trace.rows.empty()) return s;
  const double r = trace.rows.back().r_m;
  const double step = std::fabs(r - start_m);
  const double dir = r >= start_m ? 1.0 : -1.0;
  const double band = 0.02 * step;
  const double dt = core::kControlPeriodS;
  double peak = 0.0;
  std::size_t last_outside = 0;
  bool ever_outside = false;
  for (std::size_t i = 0; i < trace.rows.size(); ++i) {
    const TraceRow& row = trace.rows[i];
    const double err = r - row.x[0];
    if (std::fabs(err) > band) {
      last_outside = i;
      ever_outside = true;
    }
    peak = std::fmax(peak, -dir * err);
    s.max_following_error_m = std::fmax(s.max_following_error_m, std::fabs(row.r_m - row.x[0]));
    if (std::fabs(row.u_v) >= core::kSupplyLimitV * (1.0 - 1e-6)) s.saturation_time_s += dt;
    s.max_position_est_error_m = std::fmax(s.max_position_est_error_m, std::fabs(row.x[0] - row.xh[0]));
    const double ev = std::fabs(row.x[1] - row.xh[1]);
    s.max_velocity_est_error_mps = std::fmax(s.max_velocity_est_error_mps, ev);
    s.iae_velocity_est_m += ev * dt;
  }
  const std::size_t first_inside = ever_outside ? last_outside + 1 : 0;
  s.settled = first_inside < trace.rows.size();
  s.settling_time_s = s.settled ? trace.rows[first_inside].t_s : NAN;
  s.overshoot_pct = step > 0.0 ? 100.0 * peak / step : 0.0;
  s.final_error_m = r - trace.rows.back().x[0];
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

void print_summary(std::ostream& out, const Summary& s) {
  char line[512];
  if (s.settled)
    std::snprintf(line, sizeof line, "settling(2%%)=%.4f s", s.settling_time_s);
  else
    std::snprintf(line, sizeof line, "settling(2%%)=not settled");
  out << line;
  std::snprintf(line, sizeof line,
                " overshoot=%.3f %% saturation=%.4f s final_error=%.3e m "
                "max_est_error=%.3e m, %.3e m/s",
                s.overshoot_pct, s.saturation_time_s, s.final_error_m,
                s.max_position_est_error_m, s.max_velocity_est_error_mps);
  out << line;
  std::snprintf(line, sizeof line,
                " | after %.4f s: u_std=%.3e V u_pp=%.3e V valve_travel=%.3e V/s "
                "position_jitter=%.3e m\n",
                s.activity_from_s, s.u_std_v, s.u_peak_to_peak_v, s.valve_travel_v_per_s,
                s.position_jitter_m);
  out << line;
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
