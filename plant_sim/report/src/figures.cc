#include "aquaservo/plant_sim/figures.h"

#include <cmath>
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

constexpr const char* kStateNames[3] = {"position", "velocity", "acceleration"};
constexpr const char* kStateUnits[3] = {"[m]", "[m/s]", "[m/s^2]"};

}  // namespace

std::vector<Panel> response_panels(const Trace& t, const std::string& prefix) {
  const auto ts = times(t);
  Panel pos{prefix + "Position", "t [s]", "position [m]", {}};
  pos.series.push_back(line("x1 (piston)", ts, column(t, [](const TraceRow& r) { return r.x[0]; }), kTrue));
  pos.series.push_back(line("r (setpoint)", ts, column(t, [](const TraceRow& r) { return r.r_m; }), kThird, true));
  Panel err{prefix + "Tracking error", "t [s]", "r - x1 [m]", {}};
  err.series.push_back(line("e = r - x1", ts, column(t, [](const TraceRow& r) { return r.r_m - r.x[0]; }), kTrue));
  Panel u{prefix + "Control signal", "t [s]", "u [V]", {}};
  u.series.push_back(line("u (saturated at +/-10 V)", ts, column(t, [](const TraceRow& r) { return r.u_v; }), kEstimate));
  return {pos, err, u};
}

std::vector<Panel> state_panels(const Trace& t, const std::string& estimate_label) {
  const auto ts = times(t);
  std::vector<Panel> out;
  for (int i = 0; i < 3; ++i) {
    Panel p{std::string("True vs estimated ") + kStateNames[i], "t [s]",
            std::string(kStateNames[i]) + " " + kStateUnits[i], {}};
    std::vector<double> x, xh;
    for (const TraceRow& r : t.rows) {
      x.push_back(r.x[i]);
      xh.push_back(r.xh[i]);
    }
    p.series.push_back(line(std::string("x") + char('1' + i) + " true", ts, x, kTrue));
    p.series.push_back(line(std::string("x") + char('1' + i) + " " + estimate_label, ts, xh, kEstimate, true));
    out.push_back(p);
  }
  return out;
}

std::vector<Panel> estimation_error_panels(const Trace& t) {
  const auto ts = times(t);
  std::vector<Panel> out;
  for (int i = 0; i < 3; ++i) {
    Panel p{std::string(kStateNames[i]) + " estimation error", "t [s]",
            std::string("x") + char('1' + i) + " - xh" + char('1' + i) + " " + kStateUnits[i], {}};
    std::vector<double> e;
    for (const TraceRow& r : t.rows) e.push_back(r.x[i] - r.xh[i]);
    p.series.push_back(line("estimation error", ts, e, kEstimate));
    out.push_back(p);
  }
  return out;
}

std::vector<Panel> tracking_error_panels(const Trace& short_run, const Trace& long_run) {
  std::vector<Panel> out;
  const Trace* runs[2] = {&short_run, &long_run};
  const char* names[2] = {"Short trajectory: position error", "Long trajectory: position error"};
  for (int i = 0; i < 2; ++i) {
    Panel p{names[i], "t [s]", "r - x1 [m]", {}};
    p.series.push_back(line("e = r - x1", times(*runs[i]),
                            column(*runs[i], [](const TraceRow& r) { return r.r_m - r.x[0]; }), kTrue));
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
        branches.push_back(line("closed-loop poles as the gain rises", {z.real()}, {z.imag()}, kTrue));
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

}  // namespace aquaservo::plant_sim
