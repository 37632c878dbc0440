// `aquasim paper --out DIR`: regenerates every figure of the paper that a
// simulation can make (Figs. 1-23) and a Markdown table of the computed
// numbers beside the paper's.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/figures.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/cli/cli.h"
#include "commands.h"
#include "noise_study.h"
#include "paper_table.h"

namespace aquaservo::aquasim {

using namespace cli;
namespace {

using plant_sim::Panel;

struct Output {
  std::string dir;
  std::vector<std::pair<std::string, std::string>> files;  // name, content
  void add(const std::string& name, const std::string& title, const std::vector<Panel>& panels,
           int columns = 1) {
    files.emplace_back(name, plant_sim::render_svg(title, panels, columns == 1 ? 900 : 1200, 240, columns));
  }
};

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

Command paper_command(PaperOptions& o) {
  return {"aquasim paper", "regenerates every simulated figure of the paper (Figs. 1-23) and results.md", {
      text("--out", "DIR", o.out_dir, "a directory (created with its parents if missing)",
           "where the SVG figures and results.md are written").needed(),
  }, ""};
}

int cmd_paper(int argc, char** argv) {
  PaperOptions o;
  if (!parse(paper_command(o), argc, argv)) return 0;
  const std::string& dir = o.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);  // like mkdir -p: out/paper on a fresh clone
  if (ec || !std::filesystem::is_directory(dir))
    throw UsageError("--out: cannot create directory '" + dir + "': " +
                     (ec ? ec.message() : std::string("a file of that name exists")));
  // Every file the run will replace is checked now, not at the end.
  require_creatable("--out", dir + "/results.md");
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("fig", 0) == 0 && entry.path().extension() == ".svg")
      require_creatable("--out", entry.path().string());
  }

  const PaperRuns runs = run_paper_cases();
  const core::DesignTables& d = core::kDesign;
  Output out{dir, {}};
  const double kp = static_cast<double>(core::ControllerConfig{}.kp_v_per_m);
  // A root locus with the design gain and the imaginary-axis crossing marked.
  const auto locus = [&](const std::string& name, const std::string& title, const std::string& panel,
                         const std::function<std::vector<plant_sim::LocusPoint>(const std::vector<double>&)>& of,
                         double max_gain) {
    const auto poles_at = [&](double g) { return of({g}).back().poles; };
    std::vector<plant_sim::LocusMark> marks{
        {"Kp = " + shortest(kp) + " V/m (design point)", poles_at(kp), "s", "#2ca02c"}};
    const double cross = plant_sim::imaginary_axis_crossing(poles_at, 1.0, max_gain);
    if (std::isfinite(cross))
      marks.push_back({"imaginary-axis crossing, gain " + fmt_gain(cross) + " V/m", poles_at(cross), "d", "#ff7f0e"});
    out.add(name, title + (std::isfinite(cross) ? "" : " (no crossing up to " + fmt_gain(max_gain) + " V/m)"),
            {plant_sim::locus_panel(panel, of(plant_sim::log_gains(1, max_gain, 400)), marks)});
  };
  locus("fig01_root_locus_plant.svg", "Fig. 1: root locus of G(s) under proportional feedback",
        "1 + k G(s) = 0, k from 0 to 1e4 V/m",
        [&](const std::vector<double>& g) { return plant_sim::plant_root_locus(d, g); }, 1e4);
  locus("fig02_root_locus_state_feedback.svg", "Fig. 2: root locus with the poles moved to 0, -100, -300",
        "A - B(K + Kp C), Kp from 0 to 5e4 V/m",
        [&](const std::vector<double>& g) { return plant_sim::state_root_locus(d, g); }, 5e4);
  out.add("fig03_short_full_state.svg", "Fig. 3: short trajectory, full state measured",
          plant_sim::response_panels(runs.full[0], "Short step: "));
  out.add("fig04_long_full_state.svg", "Fig. 4: long trajectory, full state measured",
          plant_sim::response_panels(runs.full[1], "Long step: "));
  const char* names[2] = {"short", "long"};
  struct Group {
    const char* tag;
    const char* what;
    const plant_sim::Trace* traces;
    int fig_states, fig_error, fig_est;
    double zoom_s;  // > 0: estimation errors also shown over [0, zoom_s]
  };
  const Group groups[] = {
      {"observer", "observer", runs.observer, 5, -6, 0, 0.0},
      {"observer_x0_026", "observer started at 0.26 m", runs.observer_x0, 7, 9, 10, 0.04},
      {"wn_plus20", "observer, wn +20 %", runs.wn, 12, 14, 15, 0.0},
      {"kqa_plus20", "observer, Kqa +20 %", runs.kqa, 17, 19, 20, 0.0},
  };
  for (const Group& g : groups) {
    for (int s = 0; s < 2; ++s) {
      char name[96], title[160];
      std::snprintf(name, sizeof name, "fig%02d_%s_%s_states.svg", g.fig_states + s, names[s], g.tag);
      std::snprintf(title, sizeof title, "Fig. %d: %s trajectory, %s: true vs estimated states",
                    g.fig_states + s, names[s], g.what);
      out.add(name, title, plant_sim::state_panels(g.traces[s], "observer"));
      if (g.fig_est > 0) {
        std::snprintf(name, sizeof name, "fig%02d_%s_%s_estimation_error.svg", g.fig_est + s, names[s], g.tag);
        std::snprintf(title, sizeof title, "Fig. %d: %s trajectory, %s: estimation errors",
                      g.fig_est + s, names[s], g.what);
        std::vector<Panel> panels = plant_sim::estimation_error_panels(g.traces[s]);
        if (g.zoom_s > 0) {
          // The observer's transient lasts ~20 ms: full run left, its start right.
          std::vector<Panel> grid;
          for (const Panel& p : panels) {
            grid.push_back(p);
            grid.push_back(plant_sim::zoomed(p, 0.0, g.zoom_s, " (first " + shortest(g.zoom_s * 1e3) + " ms)"));
          }
          out.add(name, title, grid, 2);
        } else {
          out.add(name, title, panels);
        }
      }
    }
    const int fe = g.fig_error < 0 ? -g.fig_error : g.fig_error;
    char name[96], title[160];
    std::snprintf(name, sizeof name, "fig%02d%s_%s_position_error.svg", fe, g.fig_error < 0 ? "b" : "", g.tag);
    std::snprintf(title, sizeof title, "Fig. %d%s: position error, %s", fe, g.fig_error < 0 ? " (second)" : "", g.what);
    out.add(name, title, plant_sim::tracking_error_panels(g.traces[0], g.traces[1]));
  }
  locus("fig22_root_locus_filter_30.svg", "Fig. 22: root locus of the augmented system with a 30 rad/s filter",
        "5-state loop, u = -K[x1 x4 x5] - Kp x1, Kp from 0 to 3e4 V/m",
        [&](const std::vector<double>& g) { return plant_sim::filter_root_locus(d, 30.0, g); }, 3e4);
  out.add("fig23_filter_30.svg", "Fig. 23: position with a 30 rad/s filter (1 kHz differentiator)",
          join(plant_sim::response_panels(runs.filter30[0], "Short step: "),
               plant_sim::response_panels(runs.filter30[1], "Long step: ")));
  // Section 6 (i): the two filters side by side, 30 rad/s left, 100 rad/s right.
  std::vector<Panel> compare;
  for (int s = 0; s < 2; ++s) {
    const std::string step = s == 0 ? "Short step" : "Long step";
    const auto a = plant_sim::response_panels(runs.filter30[s], step + ", p_f = 30 rad/s: ");
    const auto b = plant_sim::response_panels(runs.filter100[s], step + ", p_f = 100 rad/s: ");
    for (int i : {0, 2}) compare.insert(compare.end(), {a[i], b[i]});
  }
  out.add("fig23b_filter_100.svg",
          "Section 6 (i): 30 rad/s filter (left, stable) vs 100 rad/s filter (right, unstable), 1 kHz",
          compare, 2);
  const NoiseStudy noise = run_noise_study();
  out.add("fig24_noise.svg",
          "Beyond the paper: valve activity and settling vs position noise, paper observer vs Kalman",
          noise_panels(noise));
  out.files.emplace_back("results.md", results_markdown(runs) + "\n" + noise_markdown(noise));

  for (const auto& [name, content] : out.files) write_output("--out", dir + "/" + name, content);
  std::printf("wrote %zu files to %s\n", out.files.size(), dir.c_str());
  return 0;
}

}  // namespace aquaservo::aquasim
