#include "paper_figures.h"

#include <cmath>
#include <cstdio>
#include <functional>

#include "aquaservo/cli/numbers.h"
#include "aquaservo/core/config.h"
#include "aquaservo/core/gains.h"
#include "aquaservo/plant_sim/figures.h"

namespace aquaservo::aquasim {

using cli::shortest;
using plant_sim::Panel;

namespace {

// A gain for a legend, to the V/m ("3600", "37037").
std::string fmt_gain(double g) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", g);
  return buf;
}

std::vector<Panel> join(std::vector<Panel> a, const std::vector<Panel>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

std::vector<Figure> paper_figures(const PaperRuns& runs, const NoiseStudy& noise, const MotionRuns& moves) {
  const core::DesignTables& d = core::kDesign;
  std::vector<Figure> out;
  const auto add = [&out](const std::string& name, const std::string& title, const std::vector<Panel>& panels,
                          int columns = 1) {
    out.push_back({name, title, panels, {columns == 1 ? 900 : 1200, 240, columns}});
  };
  const double kp = static_cast<double>(core::ControllerConfig{}.kp_v_per_m);
  // A root locus with the design gain and the imaginary-axis crossing marked.
  const auto locus = [&](const std::string& name, const std::string& title, const std::string& panel,
                         const std::function<std::vector<plant_sim::LocusPoint>(const std::vector<double>&)>& of,
                         double max_gain) {
    const auto poles_at = [&](double g) { return of({g}).back().poles; };
    std::vector<plant_sim::LocusMark> marks{
        {"Kp = " + shortest(kp) + " V/m (design point)", poles_at(kp), "s", "#2ca02c"}};
    const double cross = plant_sim::imaginary_axis_crossing(poles_at, 1.0, max_gain);
    // Only the poles on the axis: the branches that cross, once each.
    if (std::isfinite(cross))
      marks.push_back({"imaginary-axis crossing, gain " + fmt_gain(cross) + " V/m",
                       plant_sim::crossing_poles(poles_at(cross)), "d", "#ff7f0e"});
    add(name, title + (std::isfinite(cross) ? "" : " (no crossing up to " + fmt_gain(max_gain) + " V/m)"),
            {plant_sim::locus_panel(panel, of(plant_sim::log_gains(1, max_gain, 400)), marks)});
  };
  locus("fig01_root_locus_plant.svg", "Fig. 1: root locus of G(s) under proportional feedback",
        "1 + k G(s) = 0, k from 0 to 1e4 V/m",
        [&](const std::vector<double>& g) { return plant_sim::plant_root_locus(d, g); }, 1e4);
  locus("fig02_root_locus_state_feedback.svg", "Fig. 2: root locus with the poles moved to 0, -100, -300",
        "A - B(K + Kp C), Kp from 0 to 5e4 V/m",
        [&](const std::vector<double>& g) { return plant_sim::state_root_locus(d, g); }, 5e4);
  add("fig03_short_full_state.svg", "Fig. 3: short trajectory, full state measured",
          plant_sim::response_panels(runs.full[0], "Short step: "));
  add("fig04_long_full_state.svg", "Fig. 4: long trajectory, full state measured",
          plant_sim::response_panels(runs.full[1], "Long step: "));
  const char* names[2] = {"short", "long"};
  struct Group {
    const char* tag;
    const char* what;
    const plant_sim::Trace* traces;
    int fig_states, fig_error, fig_est;
    double zoom_s;  // > 0: estimation errors also shown over [0, zoom_s]
    const double* prior;  // the observer's state before its first correction, or null
    const plant_sim::Trace* nominal;  // the nominal case to compare the position error with, or null
  };
  // Under the titles of Figs. 7-11: what t = 0 shows; row 0 of a trace
  // holds the estimate after the first correction.
  const auto x0_note = [](const plant_sim::Trace* t) {
    std::string n = "\nt = 0 shows the observer's initial state [0.26 m, 0, 0] before its first correction";
    char after[96];
    if (t) std::snprintf(after, sizeof after, " (after it: %.4f m, the trace's first row)", t->rows.at(0).xh[0]);
    if (t) n += after;
    return n;
  };
  // The observer from 0.26 m: [0.26, 0, 0] before the first sample corrects it.
  const double x0_prior[3] = {static_cast<double>(0.26f), 0.0, 0.0};
  const Group groups[] = {
      {"observer", "observer", runs.observer, 5, -6, 0, 0.0, nullptr, nullptr},
      {"observer_x0_026", "observer started at 0.26 m", runs.observer_x0, 7, 9, 10, 0.04, x0_prior, runs.observer},
      {"wn_plus20", "observer, wn +20 %", runs.wn, 12, 14, 15, 0.0, nullptr, runs.observer},
      {"kqa_plus20", "observer, Kqa +20 %", runs.kqa, 17, 19, 20, 0.0, nullptr, runs.observer},
  };
  for (const Group& g : groups) {
    for (int s = 0; s < 2; ++s) {
      char name[96], title[320];
      std::snprintf(name, sizeof name, "fig%02d_%s_%s_states.svg", g.fig_states + s, names[s], g.tag);
      std::snprintf(title, sizeof title, "Fig. %d: %s trajectory, %s: true vs estimated states",
                    g.fig_states + s, names[s], g.what);
      const std::string note = g.prior ? x0_note(&g.traces[s]) : "";
      add(name, title + note, plant_sim::state_panels(g.traces[s], "observer", g.prior));
      if (g.fig_est > 0) {
        std::snprintf(name, sizeof name, "fig%02d_%s_%s_estimation_error.svg", g.fig_est + s, names[s], g.tag);
        std::snprintf(title, sizeof title, "Fig. %d: %s trajectory, %s: estimation errors",
                      g.fig_est + s, names[s], g.what);
        std::vector<Panel> panels = plant_sim::estimation_error_panels(g.traces[s], g.prior);
        if (g.zoom_s > 0) {
          // The observer's transient lasts ~20 ms: full run left, its start right.
          std::vector<Panel> grid;
          for (const Panel& p : panels) {
            grid.push_back(p);
            grid.push_back(plant_sim::zoomed(p, 0.0, g.zoom_s, " (first " + shortest(g.zoom_s * 1e3) + " ms)"));
          }
          add(name, title + note, grid, 2);
        } else {
          add(name, title + note, panels);
        }
      }
    }
    const int fe = g.fig_error < 0 ? -g.fig_error : g.fig_error;
    char name[96], title[320];
    std::snprintf(name, sizeof name, "fig%02d%s_%s_position_error.svg", fe, g.fig_error < 0 ? "b" : "", g.tag);
    std::snprintf(title, sizeof title, "Fig. %d%s: position error, %s", fe, g.fig_error < 0 ? " (second)" : "", g.what);
    add(name, title + (g.prior ? x0_note(nullptr) : std::string()),
        g.nominal ? plant_sim::tracking_error_panels(g.traces[0], g.traces[1], &g.nominal[0], &g.nominal[1],
                                                     "nominal: plant as designed, observer from y(0) (Fig. 6b)")
                  : plant_sim::tracking_error_panels(g.traces[0], g.traces[1]));
  }
  locus("fig22_root_locus_filter_30.svg", "Fig. 22: root locus of the augmented system with a 30 rad/s filter",
        "5-state loop, u = -K[x1 x4 x5] - Kp x1, Kp from 0 to 3e4 V/m",
        [&](const std::vector<double>& g) { return plant_sim::filter_root_locus(d, 30.0, g); }, 3e4);
  add("fig23_filter_30.svg", "Fig. 23: position with a 30 rad/s filter (1 kHz differentiator)",
          join(plant_sim::response_panels(runs.filter30[0], "Short step: "),
               plant_sim::response_panels(runs.filter30[1], "Long step: ")));
  // The paper's section 6 cases side by side: (ii) p_f = 30 rad/s left (its
  // Fig. 23), (i) p_f = 100 rad/s right (eigenvalues only in the paper).
  std::vector<Panel> compare;
  for (int s = 0; s < 2; ++s) {
    const std::string step = s == 0 ? "Short step" : "Long step";
    const auto a = plant_sim::response_panels(runs.filter30[s], step + ", p_f = 30 rad/s: ");
    const auto b = plant_sim::response_panels(runs.filter100[s], step + ", p_f = 100 rad/s: ");
    for (int i : {0, 2}) compare.insert(compare.end(), {a[i], b[i]});
  }
  add("fig23b_filter_100.svg",
          "Fig. 23b (beside the paper): section 6 (ii) p_f = 30 rad/s (left, stable) vs section 6 (i) "
          "p_f = 100 rad/s (right, unstable)\nfiltered 1 kHz differentiator, paper K, Kp 2500 V/m, nominal plant",
          compare, 2);
  add("fig24_noise.svg",
          "Fig. 24 (beyond the paper): valve activity and settling vs position noise, paper observer vs Kalman",
          noise_panels(noise));
  // Beyond the paper: step law vs S-curve profile + feedforward.
  add("fig25_moves_step_vs_profile.svg",
          "Fig. 25 (beyond the paper): step law vs S-curve profile + model feedforward",
          motion_panels(moves), 2);
  return out;
}

}  // namespace aquaservo::aquasim
