#include "aquaservo/plant_sim/figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace aquaservo::plant_sim {
namespace {

constexpr const char* kTrue = "#1f77b4";
constexpr const char* kEstimate = "#d62728";
constexpr const char* kThird = "#2ca02c";

std::vector<double> column(const Trace& t, double (*get)(const TraceRow&)) {
  std::vector<double> v;
  v.reserve(t.rows.size());
  for (const TraceRow& r : t.rows) v.push_back(get(r));
  return v;
}

std::vector<double> times(const Trace& t) {
  return column(t, [](const TraceRow& r) { return r.t_s; });
}

Series line(std::string label, std::vector<double> x, std::vector<double> y, const char* color,
            bool dashed = false) {
  Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.dashed = dashed;
  return s;
}

constexpr const char* kBranch = "closed-loop poles as the gain rises";

constexpr const char* kStateNames[3] = {"position", "velocity", "acceleration"};
constexpr const char* kStateUnits[3] = {"[m]", "[m/s]", "[m/s^2]"};

}  // namespace

std::vector<Panel> response_panels(const Trace& t, const std::string& prefix, double valve_limit_v) {
  const auto ts = times(t);
  Panel pos{prefix + "Position", "t [s]", "position [m]", {}};
  pos.series.push_back(line("x1 (piston)", ts, column(t, [](const TraceRow& r) { return r.x[0]; }), kTrue));
  pos.series.push_back(line("r (setpoint)", ts, column(t, [](const TraceRow& r) { return r.r_m; }), kThird, true));
  Panel err{prefix + "Tracking error", "t [s]", "r - x1 [m]", {}};
  err.series.push_back(line("e = r - x1", ts, column(t, [](const TraceRow& r) { return r.r_m - r.x[0]; }), kTrue));
  Panel u{prefix + "Control signal", "t [s]", "u [V]", {}};
  char label[64];
  std::snprintf(label, sizeof label, "u (saturated at +/-%g V)", valve_limit_v);
  u.series.push_back(line(label, ts, column(t, [](const TraceRow& r) { return r.u_v; }), kEstimate));
  return {pos, err, u};
}

std::vector<Panel> state_panels(const Trace& t, const std::string& estimate_label,
                                const double* initial_estimate) {
  std::vector<Panel> out;
  for (int i = 0; i < 3; ++i) {
    Panel p{std::string("True vs estimated ") + kStateNames[i], "t [s]",
            std::string(kStateNames[i]) + " " + kStateUnits[i], {}};
    std::vector<double> ts, x, th, xh;
    if (initial_estimate) th.push_back(0.0), xh.push_back(initial_estimate[i]);
    for (const TraceRow& r : t.rows) {
      ts.push_back(r.t_s);
      x.push_back(r.x[i]);
      th.push_back(r.t_s);
      xh.push_back(r.xh[i]);
    }
    // The axis is for the true state; a start transient of the estimate
    // far beyond it is clipped, and said so.
    double lo = 0, hi = 0, elo = 0, ehi = 0;
    std::size_t peak = 0;
    for (double v : x) lo = std::fmin(lo, v), hi = std::fmax(hi, v);
    if (i == 0) lo = *std::min_element(x.begin(), x.end()), hi = *std::max_element(x.begin(), x.end());
    for (std::size_t k = 0; k < xh.size(); ++k) {
      elo = std::fmin(elo, xh[k]), ehi = std::fmax(ehi, xh[k]);
      if (std::fabs(xh[k]) > std::fabs(xh[peak])) peak = k;
    }
    elo = std::fmin(elo, lo), ehi = std::fmax(ehi, hi);
    if (i > 0 && hi > lo && ehi - elo > kEstimateClipRatio * (hi - lo)) {
      const double pad = 0.25 * (hi - lo);
      p.y_min = lo - pad;
      p.y_max = hi + pad;
      char note[160];
      const char* unit[3] = {"m", "m/s", "m/s^2"};
      std::snprintf(note, sizeof note, "%s start transient clipped: peak %.4g %s at t = %.3g s",
                    estimate_label.c_str(), xh[peak], unit[i], th[peak]);
      p.clipped = note;
    }
    p.series.push_back(line(std::string("x") + char('1' + i) + " true", ts, x, kTrue));
    p.series.push_back(line(std::string("x") + char('1' + i) + " " + estimate_label, th, xh, kEstimate, true));
    out.push_back(p);
  }
  return out;
}

std::vector<Panel> estimation_error_panels(const Trace& t, const double* initial_estimate) {
  std::vector<Panel> out;
  for (int i = 0; i < 3; ++i) {
    Panel p{std::string(kStateNames[i]) + " estimation error", "t [s]",
            std::string("x") + char('1' + i) + " - xh" + char('1' + i) + " " + kStateUnits[i], {}};
    std::vector<double> ts, e;
    if (initial_estimate && !t.rows.empty()) ts.push_back(0.0), e.push_back(t.rows[0].x[i] - initial_estimate[i]);
    for (const TraceRow& r : t.rows) ts.push_back(r.t_s), e.push_back(r.x[i] - r.xh[i]);
    p.series.push_back(line("estimation error", ts, e, kEstimate));
    out.push_back(p);
  }
  return out;
}

std::vector<Panel> tracking_error_panels(const Trace& short_run, const Trace& long_run,
                                         const Trace* nominal_short, const Trace* nominal_long,
                                         const std::string& nominal_label) {
  std::vector<Panel> out;
  const Trace* runs[2] = {&short_run, &long_run};
  const Trace* nominal[2] = {nominal_short, nominal_long};
  const char* names[2] = {"Short trajectory: position error", "Long trajectory: position error"};
  const auto error = [](const TraceRow& r) { return r.r_m - r.x[0]; };
  for (int i = 0; i < 2; ++i) {
    Panel p{names[i], "t [s]", "r - x1 [m]", {}};
    p.series.push_back(line("e = r - x1", times(*runs[i]), column(*runs[i], error), kTrue));
    // The nominal run dashed over it: both visible where they agree.
    if (nominal[i]) p.series.push_back(line(nominal_label, times(*nominal[i]), column(*nominal[i], error), "#444444", true));
    out.push_back(p);
  }
  return out;
}

Panel zoomed(Panel p, double x_min_s, double x_max_s, const std::string& note) {
  p.x_min = x_min_s;
  p.x_max = x_max_s;
  p.title += note;
  return p;
}

Panel locus_panel(const std::string& title, const std::vector<LocusPoint>& locus,
                  const std::vector<LocusMark>& marks) {
  Panel p{title, "Re(s) [rad/s]", "Im(s) [rad/s]", {}};
  // Follow each pole from gain to gain: every branch continues at the
  // nearest pole of the next gain not yet taken (gains are dense).
  std::vector<Series> branches;
  for (const LocusPoint& pt : locus) {
    if (branches.empty()) {
      for (const auto& z : pt.poles) {
        branches.push_back(line(kBranch, {z.real()}, {z.imag()}, kTrue));
      }
      continue;
    }
    std::vector<bool> taken(pt.poles.size(), false);
    for (Series& b : branches) {
      const std::complex<double> last(b.x.back(), b.y.back());
      std::size_t best = pt.poles.size();
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < pt.poles.size(); ++j)
        if (!taken[j] && std::abs(pt.poles[j] - last) < best_d) best = j, best_d = std::abs(pt.poles[j] - last);
      if (best == pt.poles.size()) continue;
      taken[best] = true;
      b.x.push_back(pt.poles[best].real());
      b.y.push_back(pt.poles[best].imag());
    }
  }
  p.series = branches;
  // Imaginary axis, so a crossing reads at a glance.
  double ylo = 0, yhi = 0;
  for (const Series& b : branches)
    for (double y : b.y) ylo = std::fmin(ylo, y), yhi = std::fmax(yhi, y);
  Series axis = line("", {0.0, 0.0}, {ylo, yhi}, "#888", true);
  axis.legend = false;
  p.series.push_back(axis);
  Series open = line("open-loop poles (zero gain)", {}, {}, kEstimate);
  open.line = false;
  open.symbol = 'x';  // a char: GCC 12 -Wrestrict misfires on the const char* assignment here
  open.symbol_px = 7;
  if (!locus.empty())
    for (const auto& z : locus.front().poles) open.x.push_back(z.real()), open.y.push_back(z.imag());
  p.series.push_back(open);
  for (const LocusMark& m : marks) {
    Series s = line(m.label, {}, {}, m.color.c_str());
    s.line = false;
    s.symbol = m.symbol;
    s.symbol_px = 5;
    for (const auto& z : m.poles) s.x.push_back(z.real()), s.y.push_back(z.imag());
    s.on_curve = kBranch;
    p.series.push_back(s);
  }
  return p;
}

double imaginary_axis_crossing(const std::function<std::vector<std::complex<double>>(double)>& poles_at,
                               double lo, double hi, int n) {
  const auto max_re = [&](double g) {
    double m = -INFINITY;
    for (const auto& z : poles_at(g))
      if (std::abs(z) > 1e-6) m = std::fmax(m, z.real());
    return m;
  };
  double prev = lo;
  if (max_re(prev) >= 0) return NAN;
  for (int i = 1; i <= n; ++i) {
    const double g = lo * std::pow(hi / lo, static_cast<double>(i) / n);
    if (max_re(g) >= 0) {
      double a = prev, b = g;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (a + b);
        (max_re(mid) >= 0 ? b : a) = mid;
      }
      return b;
    }
    prev = g;
  }
  return NAN;
}

std::vector<std::complex<double>> crossing_poles(const std::vector<std::complex<double>>& poles,
                                                 double tol_rad_s) {
  std::vector<std::complex<double>> out;
  for (const auto& z : poles)
    if (std::fabs(z.real()) <= tol_rad_s && std::fabs(z.imag()) > tol_rad_s) out.push_back(z);
  return out;
}

}  // namespace aquaservo::plant_sim
