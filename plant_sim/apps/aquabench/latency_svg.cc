#include "latency_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace aquaservo::aquabench {
namespace {

constexpr int kBinsPerDecade = 20;
constexpr double kWidth = 760, kHeight = 440;
constexpr double kLeft = 70, kRight = 20, kTop = 40, kBottom = 60;

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

}  // namespace

std::string latency_histogram_svg(const std::vector<LatencySeries>& series,
                                  const std::string& title) {
  // Common display grid: decades from below the smallest to above the largest value.
  double lo = 1e9, hi = 0;
  std::uint64_t peak = 1;
  for (const auto& s : series)
    for (const auto& [us, n] : s.bins)
      if (n > 0) {
        lo = std::min(lo, std::max(us, 0.1));
        hi = std::max(hi, std::max(us, 0.1));
      }
  if (hi <= 0) {
    lo = 1;
    hi = 10;
  }
  const int d0 = static_cast<int>(std::floor(std::log10(lo)));
  const int d1 = std::max(d0 + 1, static_cast<int>(std::ceil(std::log10(hi * 1.0001))));
  const int nbins = (d1 - d0) * kBinsPerDecade;
  std::vector<std::vector<std::uint64_t>> grid(series.size(), std::vector<std::uint64_t>(nbins));
  for (std::size_t k = 0; k < series.size(); ++k)
    for (const auto& [us, n] : series[k].bins) {
      if (n == 0) continue;
      const double pos = (std::log10(std::max(us, 0.1)) - d0) * kBinsPerDecade;
      const int i = std::clamp(static_cast<int>(std::floor(pos)), 0, nbins - 1);
      grid[k][i] += n;
      peak = std::max(peak, grid[k][i]);
    }
  const int c1 = std::max(1, static_cast<int>(std::ceil(std::log10(static_cast<double>(peak) * 1.0001))));
  const double pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  auto x_of = [&](double decade_pos) { return kLeft + pw * decade_pos / (d1 - d0); };
  // Count axis: 0 drawn at the bottom (below 1), then decades 10^0..10^c1.
  auto y_of = [&](std::uint64_t n) {
    const double v = n == 0 ? -0.3 : std::log10(static_cast<double>(n));
    return kTop + ph * (1.0 - (v + 0.3) / (c1 + 0.3));
  };

  std::string svg = fmt("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                        "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"12\">\n",
                        kWidth, kHeight, kWidth, kHeight);
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += fmt("<text x=\"%.0f\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">", kWidth / 2) +
         escape(title) + "</text>\n";
  svg += fmt("<rect x=\"%.0f\" y=\"%.0f\" width=\"%.0f\" height=\"%.0f\" fill=\"none\" stroke=\"black\"/>\n",
             kLeft, kTop, pw, ph);
  for (int d = d0; d <= d1; ++d) {
    const double x = x_of(d - d0);
    svg += fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", x, kTop, x,
               kTop + ph);
    svg += fmt("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", x, kTop + ph + 16,
               std::pow(10.0, d));
  }
  for (int c = 0; c <= c1; ++c) {
    const double y = y_of(static_cast<std::uint64_t>(std::pow(10.0, c) + 0.5));
    svg += fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", kLeft, y,
               kLeft + pw, y);
    svg += fmt("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n", kLeft - 6, y + 4,
               std::pow(10.0, c));
  }
  svg += fmt("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">wake-up latency (us, log scale)</text>\n",
             kLeft + pw / 2, kHeight - 18);
  svg += fmt("<text transform=\"translate(18 %.1f) rotate(-90)\" text-anchor=\"middle\">"
             "samples per bin (log scale, %g bins per decade)</text>\n",
             kTop + ph / 2, kBinsPerDecade);
  for (std::size_t k = 0; k < series.size(); ++k) {
    std::string pts;
    for (int i = 0; i < nbins; ++i) {
      const double y = y_of(grid[k][i]);
      pts += fmt("%.1f,%.1f %.1f,%.1f ", x_of(static_cast<double>(i) / kBinsPerDecade), y,
                 x_of(static_cast<double>(i + 1) / kBinsPerDecade), y);
    }
    svg += "<polyline fill=\"none\" stroke-width=\"1.5\" stroke=\"" + series[k].colour +
           "\" points=\"" + pts + "\"/>\n";
    const double ly = kTop + 16 + 18.0 * static_cast<double>(k);
    svg += fmt("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke-width=\"3\" ", kLeft + pw - 190,
               ly - 4, kLeft + pw - 165, ly - 4) +
           "stroke=\"" + series[k].colour + "\"/>\n";
    svg += fmt("<text x=\"%.1f\" y=\"%.1f\">", kLeft + pw - 158, ly) + escape(series[k].name) +
           "</text>\n";
  }
  return svg + "</svg>\n";
}

}  // namespace aquaservo::aquabench
