// `aquasim plot A.csv [B.csv ...] --svg out.svg [--label NAME ...]`: one
// figure overlaying runs written by `aquasim run --csv` (or replotting one).
#include <fstream>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/svg.h"
#include "aquaservo/plant_sim/trace.h"
#include "commands.h"

namespace aquaservo::aquasim {

using namespace cli;

namespace {

constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string base_name(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

Command plot_command(PlotOptions& o) {
  return {"aquasim plot", "overlays runs written by `aquasim run --csv` in one figure (position, error, valve)", {
      output("--svg", o.svg_path, "the figure").needed(),
      text("--label", "NAME", o.last_label, "a legend entry", "legend name of the next CSV, in order (default: its file name)")
          .also([&o] { o.labels.push_back(o.last_label); })
          .repeats(),
      text("--title", "TEXT", o.title, "a title", "figure title (default: the file names)"),
  }, "", {"CSV...", "one or more trace CSVs (run, identify-run, board trace-download; columns by name: t and x1 or y, r and u where present)", &o.csv_paths, 1}};
}

int cmd_plot(int argc, char** argv) {
  PlotOptions o;
  if (!parse(plot_command(o), argc, argv)) return 0;
  if (!o.labels.empty() && o.labels.size() != o.csv_paths.size())
    throw UsageError("--label: given " + std::to_string(o.labels.size()) + " times for " +
                     std::to_string(o.csv_paths.size()) + " CSV files (give one per file, or none)");
  // Read and check every input before anything is written.
  std::vector<plant_sim::Trace> traces;
  for (const std::string& path : o.csv_paths) {
    std::ifstream in(path);
    if (!in) throw UsageError("cannot read '" + path + "'");
    plant_sim::Trace t;
    std::string why;
    if (!plant_sim::read_csv(in, t, why)) throw UsageError(path + ": " + why);
    if (!t.has(plant_sim::kColX1) && !t.has(plant_sim::kColY))
      throw UsageError(path + ": line 1: no column 'x1' or 'y' in the header (plot needs a position)");
    traces.push_back(std::move(t));
  }
  plant_sim::Panel pos{"Position", "t [s]", "position [m]", {}};
  plant_sim::Panel err{"Tracking error", "t [s]", "r - x1 [m]", {}};
  plant_sim::Panel u{"Control signal", "t [s]", "u [V]", {}};
  std::string names;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const std::string name = o.labels.empty() ? base_name(o.csv_paths[i]) : o.labels[i];
    names += (i ? ", " : "") + name;
    plant_sim::Series x, r, e, v;
    x.label = e.label = v.label = name;
    r.label = name + ": r (setpoint)";
    x.color = r.color = e.color = v.color = kColors[i % (sizeof kColors / sizeof kColors[0])];
    r.dashed = true;
    // The true position where the file has it (a simulation), else the
    // measured one (a board's or a scope's trace).
    const plant_sim::Trace& tr = traces[i];
    const bool truth = tr.has(plant_sim::kColX1);
    if (!truth) x.label = e.label = name + " (measured y)";
    for (const plant_sim::TraceRow& row : tr.rows) {
      const double p = truth ? row.x[0] : row.y_m;
      x.x.push_back(row.t_s), x.y.push_back(p);
      r.x.push_back(row.t_s), r.y.push_back(row.r_m);
      e.x.push_back(row.t_s), e.y.push_back(row.r_m - p);
      v.x.push_back(row.t_s), v.y.push_back(row.u_v);
    }
    pos.series.push_back(std::move(x));
    if (tr.has(plant_sim::kColR)) pos.series.push_back(std::move(r));
    if (tr.has(plant_sim::kColR)) err.series.push_back(std::move(e));
    if (tr.has(plant_sim::kColU)) u.series.push_back(std::move(v));
  }
  const std::string title = o.title.empty() ? "aquasim plot: " + names : o.title;
  // A panel no file has the columns for is left out.
  std::vector<plant_sim::Panel> panels{pos};
  if (!err.series.empty()) panels.push_back(err);
  if (!u.series.empty()) panels.push_back(u);
  write_output("--svg", o.svg_path, plant_sim::render_svg(title, panels));
  std::printf("wrote %s (%zu runs)\n", o.svg_path.c_str(), traces.size());
  return 0;
}

}  // namespace aquaservo::aquasim
