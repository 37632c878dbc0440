#include "aquaservo/plant_sim/valve_activity.h"

#include <cmath>

#include "aquaservo/core/model.h"

namespace aquaservo::plant_sim {

ValveActivity valve_activity(const Trace& trace, double from_s) {
  ValveActivity a{};
  a.from_s = from_s;
  double su = 0.0, sx = 0.0, lo = INFINITY, hi = -INFINITY, travel = 0.0;
  const TraceRow* prev = nullptr;
  const TraceRow* first = nullptr;
  for (const TraceRow& r : trace.rows) {
    if (r.t_s < from_s) continue;
    if (first == nullptr) first = &r;
    su += r.u_v;
    sx += r.x[0];
    lo = std::fmin(lo, r.u_v);
    hi = std::fmax(hi, r.u_v);
    if (prev != nullptr) travel += std::fabs(r.u_v - prev->u_v);
    prev = &r;
    ++a.rows;
  }
  if (a.rows == 0) return a;
  // Two passes about the mean: no cancellation at 0.28 m +/- micrometres.
  const double mu = su / a.rows, mx = sx / a.rows;
  double vu = 0.0, vx = 0.0;
  for (const TraceRow& r : trace.rows) {
    if (r.t_s < from_s) continue;
    vu += (r.u_v - mu) * (r.u_v - mu);
    vx += (r.x[0] - mx) * (r.x[0] - mx);
  }
  a.u_std_v = std::sqrt(vu / a.rows);
  a.position_jitter_m = std::sqrt(vx / a.rows);
  a.u_peak_to_peak_v = hi - lo;
  const double span_s = prev->t_s - first->t_s;
  a.travel_v_per_s = span_s > 0.0 ? travel / span_s : 0.0;
  return a;
}

double activity_window_start(const Trace& trace, const Summary& s) {
  if (trace.rows.empty()) return 0.0;
  const double half = 0.5 * trace.rows.back().t_s;
  return s.settled && s.settling_time_s > half ? s.settling_time_s : half;
}

}  // namespace aquaservo::plant_sim
