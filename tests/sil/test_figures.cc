// What a reader relies on in every figure the tools write, one check per
// family (issue 17): axis ranges contain the data they claim to show (or the
// panel says what it clipped), markers lie on their curves, legends cover no
// data, no curve or marker hides another, titles name the figure. The checks
// run on the panels before rendering (plant_sim::check_figure, the
// renderer's own layout) plus a light parse of the emitted SVG.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "aquabench/latency_svg.h"
#include "aquasim/fault_figure.h"
#include "aquasim/paper_figures.h"
#include "aquasim/run_figure.h"
#include "aquaservo/params/validate.h"
#include "aquaservo/plant_sim/param_file.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "check.h"

namespace {

using aquaservo::plant_sim::Figure;
using aquaservo::plant_sim::Panel;
using aquaservo::plant_sim::Series;

// Every defect check_figure finds, printed; true when there is none.
bool clean(const Figure& f) {
  const std::vector<std::string> issues = aquaservo::plant_sim::check_figure(f);
  for (const std::string& s : issues) std::fprintf(stderr, "  %s: %s\n", f.name.c_str(), s.c_str());
  return issues.empty();
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

const Figure* find(const std::vector<Figure>& figs, const std::string& name) {
  for (const Figure& f : figs)
    if (f.name == name) return &f;
  std::fprintf(stderr, "  no figure %s\n", name.c_str());
  return nullptr;
}

// The figure title as the SVG shows it (first <text> element).
std::string svg_title(const std::string& svg) {
  const std::size_t a = svg.find("<text");
  const std::size_t b = svg.find('>', a);
  return svg.substr(b + 1, svg.find("</text>", b) - b - 1);
}

// Root loci (Figs. 1, 2, 22): the crossing is marked only where a complex
// branch crosses the imaginary axis, once per branch (a conjugate pair),
// every mark lies on a branch.
void root_loci(const std::vector<Figure>& figs) {
  for (const char* name : {"fig01_root_locus_plant.svg", "fig02_root_locus_state_feedback.svg",
                           "fig22_root_locus_filter_30.svg"}) {
    const Figure* f = find(figs, name);
    CHECK(f != nullptr);
    if (!f) continue;
    CHECK(clean(*f));
    CHECK(f->title.rfind("Fig. ", 0) == 0);
    const Panel& p = f->panels.at(0);
    int crossings = 0, design_marks = 0;
    for (const Series& s : p.series) {
      if (contains(s.label, "design point")) {
        design_marks += static_cast<int>(s.x.size());
        CHECK(!s.on_curve.empty());
      }
      if (!contains(s.label, "imaginary-axis crossing")) continue;
      CHECK(!s.on_curve.empty());
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        ++crossings;
        CHECK(std::fabs(s.x[i]) < 0.5);    // on the axis: |Re| < 0.5 rad/s
        CHECK(std::fabs(s.y[i]) > 100.0);  // a complex pair (~180 rad/s), never the real axis
      }
    }
    std::printf("%s: %d crossing marks\n", name, crossings);
    CHECK(design_marks >= 3);  // every closed-loop pole at the design gain
    // One complex pair crosses in each (Fig. 1 at 3600 V/m, the paper's
    // stability limit; Fig. 2 at about 37000; Fig. 22 at about 2940).
    CHECK(crossings == 2);
  }
}

// Time responses (Figs. 3-23b, 25): every panel clean; the observer from
// 0.26 m starts from its initial state; Figs. 9, 14, 19 carry the nominal
// run to compare against; 23b is named after the paper's section 6 cases.
void time_responses(const std::vector<Figure>& figs) {
  for (const Figure& f : figs) {
    if (contains(f.name, "root_locus") || contains(f.name, "fig24")) continue;
    CHECK(clean(f));
    CHECK(f.title.rfind("Fig. ", 0) == 0);
  }
  for (const char* name : {"fig07_short_observer_x0_026_states.svg", "fig08_long_observer_x0_026_states.svg"}) {
    const Figure* f = find(figs, name);
    CHECK(f != nullptr);
    if (!f) continue;
    // Position estimate starts at the observer's 0.26 m, at t = 0.
    bool from_x0 = false;
    for (const Series& s : f->panels.at(0).series)
      if (contains(s.label, "observer")) from_x0 = s.x.at(0) == 0.0 && std::fabs(s.y.at(0) - 0.26) < 1e-6;
    CHECK(from_x0);
    // Velocity and acceleration axes show the true states: the true
    // state's span fills at least a third of the axis.
    for (int i = 1; i < 3; ++i) {
      const Panel& p = f->panels.at(static_cast<std::size_t>(i));
      double lo = INFINITY, hi = -INFINITY;
      for (const Series& s : p.series)
        if (contains(s.label, "true"))
          for (double y : s.y) lo = std::fmin(lo, y), hi = std::fmax(hi, y);
      CHECK(!std::isnan(p.y_min) && !std::isnan(p.y_max));
      CHECK(!p.clipped.empty());
      CHECK(hi - lo > (p.y_max - p.y_min) / 3.0);
    }
  }
  for (const char* name : {"fig09_observer_x0_026_position_error.svg", "fig14_wn_plus20_position_error.svg",
                           "fig19_kqa_plus20_position_error.svg"}) {
    const Figure* f = find(figs, name);
    CHECK(f != nullptr);
    if (!f) continue;
    for (const Panel& p : f->panels) {
      bool nominal = false;
      for (const Series& s : p.series) nominal = nominal || contains(s.label, "nominal");
      CHECK(nominal);
    }
  }
  const Figure* f = find(figs, "fig23b_filter_100.svg");
  CHECK(f != nullptr);
  if (f) {
    CHECK(contains(f->title, "section 6 (ii)"));  // p_f = 30 rad/s, the paper's Fig. 23
    CHECK(contains(f->title, "section 6 (i)"));   // p_f = 100 rad/s
    CHECK(!contains(f->title, "Section 6 (i):"));
  }
}

// Noise study (Fig. 24): decade axes in real units (um, V), named Fig. 24.
void noise_study(const std::vector<Figure>& figs) {
  const Figure* f = find(figs, "fig24_noise.svg");
  CHECK(f != nullptr);
  if (!f) return;
  CHECK(clean(*f));
  CHECK(f->title.rfind("Fig. 24", 0) == 0);
  for (const Panel& p : f->panels) {
    CHECK(p.log_x);
    CHECK(!contains(p.x_label, "log10"));
    CHECK(!contains(p.y_label, "log10"));
    CHECK(p.series.at(0).x.front() == 1.0);  // 1 um, a real value
    CHECK(p.series.at(0).x.back() == 100.0);
  }
  CHECK(f->panels.at(0).log_y);
  const std::string svg = aquaservo::plant_sim::render_svg(*f);
  CHECK(svg_title(svg).rfind("Fig. 24", 0) == 0);
  for (const char* tick : {">1</text>", ">10</text>", ">100</text>", ">0.01</text>", ">0.1</text>"})
    CHECK(contains(svg, tick));
}

// Fault campaign: a detection marker on its own curve for every detected
// 0.1 s case, no curve or marker hidden (load-jam: both steps coincide).
void fault_campaign() {
  const auto results = aquaservo::plant_sim::run_fault_campaign();
  const Figure f = aquaservo::aquasim::campaign_figure(results);
  CHECK(clean(f));
  CHECK(contains(f.title, "Fault campaign"));
  int expected = 0, marked = 0;
  for (const auto& o : results) expected += (std::fabs(o.t_s - 0.1) < 1e-9 && o.detected) ? 1 : 0;
  for (const Panel& p : f.panels)
    for (const Series& s : p.series)
      if (!s.on_curve.empty() && !s.vertical) marked += static_cast<int>(s.x.size());
  std::printf("fault campaign: %d detections at 0.1 s, %d marked\n", expected, marked);
  CHECK(expected == 18);
  CHECK(marked == expected);
}

// Latency histograms: the title says the policy and whether pinned, from
// the run itself; two different runs never share a title.
void latency() {
  using aquaservo::aquabench::jitter_title;
  const std::string unpinned = jitter_title({10, 80, -1, true, false, "machine"});
  const std::string pinned = jitter_title({10, 80, 1, true, true, "machine"});
  const std::string refused = jitter_title({10, 80, 1, true, false, "machine"});
  CHECK(unpinned != pinned);
  CHECK(contains(unpinned, "SCHED_FIFO 80") && contains(unpinned, "not pinned"));
  CHECK(contains(pinned, "pinned to CPU 1") && !contains(pinned, "not pinned"));
  CHECK(contains(refused, "not pinned"));
  CHECK(contains(jitter_title({10, 0, -1, false, false, "m"}), "SCHED_OTHER"));
  aquaservo::aquabench::LatencySeries s{"aquaservo loop", "#1f77b4", {}, {}};
  for (int us = 5; us < 400; us += 3) s.bins.emplace_back(us, static_cast<std::uint64_t>(1 + 5000 / us));
  s.marks = {5, 20, 200, 300, 398};
  const Figure fig = aquaservo::aquabench::latency_histogram_figure({s}, pinned);
  CHECK(clean(fig));
}

// `aquasim run --svg`: a sine titled by amplitude, frequency and centre,
// its legends clear of the curves; a --params run names its file.
void run_svg() {
  namespace as = aquaservo::aquasim;
  const auto figure_of = [](std::vector<std::string> args) {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    as::RunOptions o;
    as::parse_run_options(static_cast<int>(argv.size()), argv.data(), o);
    return as::run_figure(o, aquaservo::plant_sim::run_sil(o.spec));
  };
  const Figure sine = figure_of({"run", "--start", "0.25", "--sine", "0.01:1", "--duration", "3"});
  CHECK(clean(sine));
  CHECK(contains(sine.title, "Sine 10 mm, 1 Hz around 0.25 m"));
  const Figure step = figure_of({"run", "--scenario", "long"});
  CHECK(clean(step));
  CHECK(contains(step.title, "Long trajectory 0.25 -> 0.28 m"));
  CHECK(contains(step.title, "nominal plant"));
  // --observer-x0: the estimate starts at the given state, the transient clipped and said.
  const Figure x0 = figure_of({"run", "--scenario", "short", "--observer-x0", "0.26"});
  CHECK(clean(x0));
  CHECK(std::fabs(x0.panels.at(3).series.at(1).y.at(0) - 0.26) < 1e-6);
  CHECK(!x0.panels.at(4).clipped.empty());
  const std::string path = "test_figures_params.txt";
  std::ofstream(path) << aquaservo::plant_sim::format_param_file(aquaservo::params::kDefaults);
  const Figure file = figure_of({"run", "--scenario", "short", "--params", path});
  CHECK(clean(file));
  CHECK(!contains(file.title, "nominal plant"));
  CHECK(contains(file.title, "plant of " + path));
  std::remove(path.c_str());
}

}  // namespace

int main() {
  const auto runs = aquaservo::aquasim::run_paper_cases();
  const auto noise = aquaservo::aquasim::run_noise_study();
  const auto moves = aquaservo::aquasim::run_motion_cases();
  const std::vector<Figure> figs = aquaservo::aquasim::paper_figures(runs, noise, moves);
  CHECK(figs.size() == 27);
  // The emitted SVG says what the model says: its first text is the title,
  // and a clipped panel's note is printed.
  for (const Figure& f : figs) {
    const std::string svg = aquaservo::plant_sim::render_svg(f);
    CHECK(svg_title(svg) == f.title.substr(0, f.title.find('\n')));
    for (const Panel& p : f.panels)
      if (!p.clipped.empty()) CHECK(contains(svg, p.clipped));
  }
  root_loci(figs);
  time_responses(figs);
  noise_study(figs);
  fault_campaign();
  latency();
  run_svg();
  return aquaservo::test::finish("test_figures");
}
