#include "latency_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "aquaservo/plant_sim/svg.h"

namespace aquaservo::aquabench {
namespace {

constexpr int kBinsPerDecade = 20;
constexpr double kDeadlineUs = 1000.0;  // one control period

std::string us_text(double us) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", us);
  return buf;
}

}  // namespace

plant_sim::Figure latency_histogram_figure(const std::vector<LatencySeries>& series,
                                           const std::string& title) {
  // Common bins: decades from below the smallest to above the largest value
  // (and the deadline, so its line is always on the axis).
  double lo = kDeadlineUs, hi = kDeadlineUs;
  for (const auto& s : series)
    for (const auto& [us, n] : s.bins)
      if (n > 0) lo = std::min(lo, std::max(us, 0.1)), hi = std::max(hi, std::max(us, 0.1));
  const int d0 = static_cast<int>(std::floor(std::log10(lo)));
  const int d1 = std::max(d0 + 1, static_cast<int>(std::ceil(std::log10(hi * 1.0001))));
  const int nbins = (d1 - d0) * kBinsPerDecade;
  const auto edge = [&](int i) { return std::pow(10.0, d0 + static_cast<double>(i) / kBinsPerDecade); };
  const auto bin_of = [&](double us) {
    const double pos = (std::log10(std::max(us, 0.1)) - d0) * kBinsPerDecade;
    return std::clamp(static_cast<int>(std::floor(pos)), 0, nbins - 1);
  };

  plant_sim::Panel p;
  p.title = "wake-up latency histogram (" + std::to_string(kBinsPerDecade) + " bins per decade)";
  p.x_label = "wake-up latency [\u00b5s] (log scale)";
  p.y_label = "samples per bin (log scale)";
  p.log_x = p.log_y = true;
  p.x_min = edge(0);
  p.x_max = edge(nbins);
  double peak = 1;
  const char* symbols[4] = {"o", "s", "d", "x"};
  std::vector<plant_sim::Series> marks;
  for (const LatencySeries& s : series) {
    std::vector<std::uint64_t> grid(static_cast<std::size_t>(nbins), 0);
    for (const auto& [us, n] : s.bins)
      if (n != 0) grid[static_cast<std::size_t>(bin_of(us))] += n;
    plant_sim::Series line;
    line.label = s.name;
    line.color = s.colour;
    for (int i = 0; i < nbins; ++i) {
      const double c = static_cast<double>(grid[static_cast<std::size_t>(i)]);
      peak = std::max(peak, c);
      // A step per bin; an empty bin breaks the line (no zero on a log axis).
      line.x.insert(line.x.end(), {edge(i), edge(i + 1)});
      line.y.insert(line.y.end(), {c > 0 ? c : NAN, c > 0 ? c : NAN});
    }
    const std::pair<const char*, double> pct[4] = {
        {"p50", s.marks.p50}, {"p99", s.marks.p99}, {"p99.9", s.marks.p999}, {"max", s.marks.max}};
    for (int k = 0; k < 4; ++k) {
      if (!(pct[k].second > 0)) continue;
      plant_sim::Series m;
      m.label = s.name + " " + pct[k].first + " " + us_text(pct[k].second) + " \u00b5s";
      m.color = s.colour;
      m.line = false;
      m.symbol = symbols[k];
      m.symbol_px = 5;
      m.on_curve = s.name;  // at its bin's count, on the step line (check_figure)
      const double c = static_cast<double>(grid[static_cast<std::size_t>(bin_of(pct[k].second))]);
      m.x = {pct[k].second};
      m.y = {std::max(c, 1.0)};
      marks.push_back(m);
    }
    p.series.push_back(std::move(line));
  }
  p.y_min = 0.5;
  p.y_max = peak * 3;
  plant_sim::Series deadline;
  deadline.label = "1 ms deadline (one period)";
  deadline.color = "#555";
  deadline.dashed = true;
  deadline.x = {kDeadlineUs, kDeadlineUs};
  deadline.y = {p.y_min, p.y_max};
  p.series.push_back(deadline);
  p.series.insert(p.series.end(), marks.begin(), marks.end());
  return {"", title, {p}, {900, 420, 1}};
}

std::string latency_histogram_svg(const std::vector<LatencySeries>& series, const std::string& title) {
  return plant_sim::render_svg(latency_histogram_figure(series, title));
}

std::string jitter_title(const JitterRun& r) {
  std::string t = "Wake-up latency at 1 kHz, " + std::to_string(r.seconds) + " s, ";
  t += r.fifo ? "SCHED_FIFO " + std::to_string(r.priority)
              : std::string(r.priority > 0 ? "SCHED_OTHER (SCHED_FIFO refused)" : "SCHED_OTHER");
  if (r.pinned) t += ", pinned to CPU " + std::to_string(r.cpu);
  else if (r.cpu >= 0) t += ", not pinned (pinning to CPU " + std::to_string(r.cpu) + " refused)";
  else t += ", not pinned";
  return t + "\n" + r.machine;
}

}  // namespace aquaservo::aquabench
