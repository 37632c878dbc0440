// aquabench montecarlo: nonlinear plants drawn in the ranges of McRanges
// (seeded), each through the short and the long step with the firmware's
// nominal design; fraction settled and the settling-time distribution.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "aquaservo/cli/numbers.h"
#include "aquaservo/cli/output.h"
#include "aquaservo/plant_sim/montecarlo.h"
#include "aquaservo/plant_sim/svg.h"
#include "commands.h"
#include "report.h"

namespace aquaservo::aquabench {
namespace {

constexpr const char* kNames[2] = {"short", "long"};

// Settling-time histogram of one scenario as a step outline, 5 ms bins.
plant_sim::Series histogram(const std::vector<double>& t_s, const std::string& color) {
  plant_sim::Series s;
  s.label = "plants per 5 ms bin";
  s.color = color;
  const double bin = 0.005;
  std::vector<int> counts(200, 0);  // 0 .. 1 s
  for (double t : t_s) counts[std::min<std::size_t>(static_cast<std::size_t>(t / bin), counts.size() - 1)]++;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    s.x.push_back(i * bin);
    s.y.push_back(counts[i]);
    s.x.push_back((i + 1) * bin);
    s.y.push_back(counts[i]);
  }
  return s;
}

}  // namespace

cli::Command montecarlo_command(MonteCarloOptions& o) {
  return {"aquabench montecarlo",
          "nonlinear plants drawn in stated ranges through the short and long steps (nominal design)", {
      cli::integer("--plants", "N", "", o.plants, 1, 100000, "number of plants drawn"),
      cli::integer("--seed", "S", "", o.seed, 0, UINT64_MAX, "seed of the draw (logged)"),
      cli::number("--integral", "W", "rad/s", o.integral_rad_s, 0.0, 20.0,
                  "outer-loop integral action wi of every plant's loop (design.integral_rad_s; 0: off)"),
      cli::output("--json", o.json_path, "results as JSON", cli::kStdoutAllowed),
      cli::output("--svg", o.svg_path, "settling-time histograms"),
  }, "ranges: docs/results.md (Monte Carlo); a run settles when it stays in the 2 % band to the end of 1 s."};
}

int cmd_montecarlo(int argc, char** argv) {
  MonteCarloOptions o;
  if (!cli::parse(montecarlo_command(o), argc, argv)) return 0;
  std::FILE* report = o.json_path == "-" ? stderr : stdout;
  std::fprintf(report, "aquabench montecarlo: %d nonlinear plants, seed %llu, integral action %g rad/s\n",
               o.plants, static_cast<unsigned long long>(o.seed), o.integral_rad_s);
  const std::vector<plant_sim::McResult> results =
      plant_sim::run_montecarlo(o.plants, o.seed, [](int i, int n) {
        if (i % 100 == 0 || i == n) std::fprintf(stderr, "\r  %d/%d plants", i, n);
        if (i == n) std::fputc('\n', stderr);
      }, true, o.integral_rad_s);

  std::string json = "{\n  \"plants\": " + std::to_string(o.plants) + ", \"seed\": " + std::to_string(o.seed) +
                     ", \"integral_rad_s\": " + json_number(o.integral_rad_s);
  std::vector<plant_sim::Panel> panels;
  std::fprintf(report, "  step   settled   offset  oscill.  ts p5    p50     p95     max [s]  overshoot p50  p95 [%%]\n");
  for (int s = 0; s < 2; ++s) {
    std::vector<double> ts, os;
    int offset = 0, oscillating = 0;
    const double band = s == 0 ? 0.02 * 0.005 : 0.02 * 0.03;
    for (const plant_sim::McResult& r : results) {
      os.push_back(r.overshoot_pct[s]);
      if (r.settled[s]) {
        ts.push_back(r.settling_time_s[s]);
      } else if (r.residual_pp_m[s] > band) {
        ++oscillating;  // still moving by more than the band at the end
      } else {
        ++offset;  // at rest outside the band: steady-state error
      }
    }
    const double frac = static_cast<double>(ts.size()) / o.plants;
    const double p5 = plant_sim::percentile(ts, 5), p50 = plant_sim::percentile(ts, 50);
    const double p95 = plant_sim::percentile(ts, 95), pmax = plant_sim::percentile(ts, 100);
    std::fprintf(report, "  %-5s  %6.2f %%  %6d  %6d   %.4f  %.4f  %.4f  %.4f   %.2f  %.2f\n", kNames[s],
                 100 * frac, offset, oscillating, p5, p50, p95, pmax, plant_sim::percentile(os, 50),
                 plant_sim::percentile(os, 95));
    json += std::string(",\n  \"") + kNames[s] + "\": {\"settled_fraction\": " + json_number(frac) +
            ", \"not_settled_offset\": " + std::to_string(offset) +
            ", \"not_settled_oscillating\": " + std::to_string(oscillating) +
            ", \"settling_s\": {\"p5\": " + json_number(p5) + ", \"p50\": " + json_number(p50) +
            ", \"p95\": " + json_number(p95) + ", \"max\": " + json_number(pmax) + "}" +
            ", \"overshoot_pct\": {\"p50\": " + json_number(plant_sim::percentile(os, 50)) +
            ", \"p95\": " + json_number(plant_sim::percentile(os, 95)) + "}}";
    plant_sim::Panel panel;
    panel.title = std::string(kNames[s]) + " step: 2 % settling time of the settled plants (" +
                  cli::shortest(std::round(1000 * frac) / 10) + " % settled)";
    panel.x_label = "settling time [s]";
    panel.y_label = "plants";
    panel.series.push_back(histogram(ts, s == 0 ? "#1f77b4" : "#d62728"));
    panels.push_back(panel);
  }
  json += "\n}\n";
  if (!o.json_path.empty()) cli::write_output("--json", o.json_path, json);
  if (!o.svg_path.empty())
    cli::write_output("--svg", o.svg_path,
                      plant_sim::render_svg("Monte Carlo: " + std::to_string(o.plants) +
                                                " nonlinear plants, seed " + std::to_string(o.seed) +
                                                (o.integral_rad_s > 0.0 ? ", integral action " + cli::shortest(o.integral_rad_s) + " rad/s" : ""),
                                            panels));
  return 0;
}

}  // namespace aquaservo::aquabench
