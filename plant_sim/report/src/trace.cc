#include "aquaservo/plant_sim/trace.h"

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
