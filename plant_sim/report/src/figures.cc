#include "aquaservo/plant_sim/figures.h"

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

constexpr const char* kStateNames[3] = {"position", "velocity", "acceleration"};
constexpr const char* kStateUnits[3] = {"[m]", "[m/s]", "[m/s^2]"};

}  // namespace

std::vector<Panel> response_panels(const Trace& t) {
  const auto ts = times(t);
  Panel pos{"Position", "t [s]", "position [m]", {}};
  pos.series.push_back({"x1 (piston)", ts, column(t, [](const TraceRow& r) { return r.x[0]; }), kTrue});
  pos.series.push_back({"r (setpoint)", ts, column(t, [](const TraceRow& r) { return r.r_m; }), kThird, true});
  Panel err{"Tracking error", "t [s]", "r - x1 [m]", {}};
  err.series.push_back({"e = r - x1", ts, column(t, [](const TraceRow& r) { return r.r_m - r.x[0]; }), kTrue});
  Panel u{"Control signal", "t [s]", "u [V]", {}};
  u.series.push_back({"u (saturated at +/-10 V)", ts, column(t, [](const TraceRow& r) { return r.u_v; }), kEstimate});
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
    p.series.push_back({std::string("x") + char('1' + i) + " true", ts, x, kTrue});
    p.series.push_back({std::string("x") + char('1' + i) + " " + estimate_label, ts, xh, kEstimate, true});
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
    p.series.push_back({"estimation error", ts, e, kEstimate});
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
    p.series.push_back({"e = r - x1", times(*runs[i]),
                        column(*runs[i], [](const TraceRow& r) { return r.r_m - r.x[0]; }), kTrue});
    out.push_back(p);
  }
  return out;
}

Panel locus_panel(const std::string& title, const std::vector<LocusPoint>& locus) {
  Panel p{title, "Re(s) [rad/s]", "Im(s) [rad/s]", {}};
  Series branches{"closed-loop poles as the gain rises", {}, {}, kTrue, false, true};
  Series open{"poles at zero gain", {}, {}, kEstimate, false, true};
  for (const LocusPoint& pt : locus)
    for (const auto& pole : pt.poles) {
      Series& s = pt.gain == 0.0 ? open : branches;
      s.x.push_back(pole.real());
      s.y.push_back(pole.imag());
    }
  p.series = {branches, open};
  return p;
}

}  // namespace aquaservo::plant_sim
