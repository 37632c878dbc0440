#include "aquaservo/plant_sim/move_metrics.h"

#include <algorithm>
#include <cmath>

#include "aquaservo/core/model.h"

namespace aquaservo::plant_sim {

MoveMetrics move_metrics(const Trace& trace, RowRange rows, double start_m, double target_m) {
  MoveMetrics m{};
  m.start_m = start_m;
  m.target_m = target_m;
  rows.last = std::min(rows.last, trace.rows.size());
  if (rows.first >= rows.last) return m;
  const double size = std::fabs(target_m - start_m);
  const double dir = target_m >= start_m ? 1.0 : -1.0;
  m.band_m = std::fmax(kBandFraction * size, kBandFloorM);
  m.from_s = trace.rows[rows.first].t_s;
  m.to_s = trace.rows[rows.last - 1].t_s;
  double peak = 0.0;
  double sum_sq = 0.0;
  std::size_t first_inside = rows.first;
  for (std::size_t i = rows.first; i < rows.last; ++i) {
    const TraceRow& row = trace.rows[i];
    const double err = target_m - row.x[0];
    if (std::fabs(err) > m.band_m) first_inside = i + 1;
    peak = std::fmax(peak, -dir * err);
    const double f = row.r_m - row.x[0];
    m.peak_following_m = std::fmax(m.peak_following_m, std::fabs(f));
    sum_sq += f * f;
  }
  m.settled = first_inside < rows.last;
  if (m.settled) m.move_time_s = periods_s(first_inside - rows.first);
  m.settle_row = first_inside;
  m.overshoot_pct = size > 0.0 ? 100.0 * peak / size : 0.0;
  m.final_error_m = target_m - trace.rows[rows.last - 1].x[0];
  m.rms_following_m = std::sqrt(sum_sq / static_cast<double>(rows.last - rows.first));
  return m;
}

TrackingMetrics tracking_metrics(const Trace& trace, RowRange rows) {
  TrackingMetrics m{};
  rows.last = std::min(rows.last, trace.rows.size());
  if (rows.first >= rows.last) return m;
  m.from_s = trace.rows[rows.first].t_s;
  m.to_s = trace.rows[rows.last - 1].t_s;
  double sum_sq = 0.0;
  for (std::size_t i = rows.first; i < rows.last; ++i) {
    const double e = trace.rows[i].r_m - trace.rows[i].x[0];
    m.peak_error_m = std::fmax(m.peak_error_m, std::fabs(e));
    sum_sq += e * e;
  }
  m.rows = rows.last - rows.first;
  m.rms_error_m = std::sqrt(sum_sq / static_cast<double>(m.rows));
  return m;
}

SineFit fit_sine(const Trace& trace, RowRange rows, double w_rad_s, bool position) {
  SineFit f{};
  rows.last = std::min(rows.last, trace.rows.size());
  if (rows.first >= rows.last) return f;
  // Normal equations of [1 sin cos] p = v. The offset is taken out first
  // (v - v0, v0 the first sample) so the sums do not lose the micrometres
  // of a 0.25 m position to cancellation.
  const double v0 = position ? trace.rows[rows.first].x[0] : trace.rows[rows.first].r_m;
  double A[3][4] = {};
  for (std::size_t i = rows.first; i < rows.last; ++i) {
    const TraceRow& row = trace.rows[i];
    const double b[3] = {1.0, std::sin(w_rad_s * row.t_s), std::cos(w_rad_s * row.t_s)};
    const double v = (position ? row.x[0] : row.r_m) - v0;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) A[r][c] += b[r] * b[c];
      A[r][3] += b[r] * v;
    }
  }
  // Gauss-Jordan with partial pivoting on the 3x4 augmented matrix.
  for (int c = 0; c < 3; ++c) {
    int p = c;
    for (int r = c + 1; r < 3; ++r)
      if (std::fabs(A[r][c]) > std::fabs(A[p][c])) p = r;
    if (!(std::fabs(A[p][c]) > 0.0)) return f;
    for (int k = 0; k < 4; ++k) std::swap(A[c][k], A[p][k]);
    for (int r = 0; r < 3; ++r) {
      if (r == c) continue;
      const double g = A[r][c] / A[c][c];
      for (int k = c; k < 4; ++k) A[r][k] -= g * A[c][k];
    }
  }
  const double c = A[0][3] / A[0][0], a = A[1][3] / A[1][1], b = A[2][3] / A[2][2];
  f.amplitude = std::hypot(a, b);
  f.phase_rad = std::atan2(b, a);
  f.offset = v0 + c;
  f.ok = true;
  return f;
}

RowRange whole_periods(const Trace& trace, double f_hz, int skip_periods) {
  RowRange r{};
  if (!(f_hz > 0.0) || trace.rows.empty()) return r;
  const double dt = core::kControlPeriodS;
  const double period_rows = 1.0 / (f_hz * dt);
  const auto from = static_cast<std::size_t>(std::ceil(skip_periods * period_rows - 1e-9));
  if (from >= trace.rows.size()) return r;
  const auto n = static_cast<std::size_t>(std::floor((trace.rows.size() - from) / period_rows + 1e-9));
  if (n == 0) return r;
  r.first = from;
  r.last = from + static_cast<std::size_t>(std::llround(static_cast<double>(n) * period_rows));
  r.last = std::min(r.last, trace.rows.size());
  return r;
}

double saturated_time_s(const Trace& trace, std::int32_t lo_code, std::int32_t hi_code) {
  std::size_t n = 0;
  for (const TraceRow& row : trace.rows)
    if (row.valve_code >= hi_code || row.valve_code <= lo_code) ++n;
  return periods_s(n);
}

}  // namespace aquaservo::plant_sim
