#include "svg_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace aquaservo::plant_sim::detail {
namespace {

Range padded(double lo, double hi) {
  if (!(hi > lo)) {
    const double pad = std::fabs(lo) > 0 ? std::fabs(lo) * 0.1 : 1.0;
    return {lo - pad, hi + pad};
  }
  const double pad = (hi - lo) * 0.05;
  return {lo - pad, hi + pad};
}


}  // namespace

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}


double tick_step(double span) {
  const double raw = span / 6.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

double axis_value(double v, bool log) { return log ? (v > 0 ? std::log10(v) : NAN) : v; }

Frame frame_of(const Panel& p, double x0, double y0, double w, double h) {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (const Series& s : p.series)
    for (std::size_t i = 0; i < s.x.size() && (s.vertical || i < s.y.size()); ++i) {
      const double x = axis_value(s.x[i], p.log_x), y = s.vertical ? 0.0 : axis_value(s.y[i], p.log_y);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      if (!std::isnan(p.x_min) && s.x[i] < p.x_min) continue;
      if (!std::isnan(p.x_max) && s.x[i] > p.x_max) continue;
      xlo = std::min(xlo, x); xhi = std::max(xhi, x);
      if (s.vertical) continue;  // spans the panel: no y of its own
      ylo = std::min(ylo, y); yhi = std::max(yhi, y);
    }
  if (!std::isfinite(xlo)) { xlo = 0; xhi = 1; ylo = 0; yhi = 1; }
  Range xr = padded(xlo, xhi), yr = padded(ylo, yhi);
  if (!std::isnan(p.x_min)) xr.lo = axis_value(p.x_min, p.log_x);
  if (!std::isnan(p.x_max)) xr.hi = axis_value(p.x_max, p.log_x);
  if (!std::isnan(p.y_min)) yr.lo = axis_value(p.y_min, p.log_y);
  if (!std::isnan(p.y_max)) yr.hi = axis_value(p.y_max, p.log_y);
  return {x0, y0, w, h, xr, yr, p.log_x, p.log_y};
}

bool same_entry(const Series& a, const Series& b) {
  return a.label == b.label && a.color == b.color && a.dashed == b.dashed && a.symbol == b.symbol &&
         a.line == b.line && a.markers == b.markers;
}

// How many of the panel's drawn points (segments sampled every few px) fall
// inside the box: the legend goes where this is smallest.
int covered(const Panel& p, const Frame& f, double bx, double by, double bw, double bh) {
  int count = 0;
  auto inside = [&](double x, double y) { return x >= bx && x <= bx + bw && y >= by && y <= by + bh; };
  for (const Series& s : p.series) {
    if (s.vertical) {
      for (double xv : s.x)
        if (std::isfinite(f.px(xv)) && f.px(xv) >= bx && f.px(xv) <= bx + bw) count += static_cast<int>(bh / 4);
      continue;
    }
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      const double x = f.px(s.x[i]), y = f.py(s.y[i]);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      if (inside(x, y)) ++count;
      if (i + 1 < n && s.line && !s.markers) {
        const double x2 = f.px(s.x[i + 1]), y2 = f.py(s.y[i + 1]);
        if (!std::isfinite(x2) || !std::isfinite(y2)) continue;
        const int steps = std::min(200, static_cast<int>(std::hypot(x2 - x, y2 - y) / 4.0));
        for (int k = 1; k < steps; ++k)
          if (inside(x + (x2 - x) * k / steps, y + (y2 - y) * k / steps)) ++count;
      }
    }
  }
  return count;
}

Legend place_legend(const Panel& p, const Frame& f) {
  Legend g;
  for (const Series& s : p.series) {
    if (!s.legend || s.label.empty()) continue;
    bool seen = false;
    for (const Series* e : g.entries) seen = seen || same_entry(*e, s);
    if (!seen) g.entries.push_back(&s);
  }
  if (g.entries.empty()) return g;
  std::size_t longest = 0;
  for (const Series* e : g.entries) longest = std::max(longest, e->label.size());
  g.w = 40 + 6.2 * static_cast<double>(longest);
  g.h = 8 + 15.0 * static_cast<double>(g.entries.size());
  const double m = 6;
  // The four corners, then along the top and bottom edges (between event
  // lines, say).
  std::vector<std::pair<double, double>> spots = {{f.x0 + f.w - g.w - m, f.y0 + m},
                                                  {f.x0 + m, f.y0 + m},
                                                  {f.x0 + f.w - g.w - m, f.y0 + f.h - g.h - m},
                                                  {f.x0 + m, f.y0 + f.h - g.h - m}};
  for (int i = 5; i >= 1; --i)
    for (double y : {f.y0 + m, f.y0 + f.h - g.h - m}) spots.emplace_back(f.x0 + m + i * (f.w - g.w - 2 * m) / 6, y);
  std::size_t best = 0;
  int best_count = covered(p, f, spots[0].first, spots[0].second, g.w, g.h);
  for (std::size_t c = 1; c < spots.size() && best_count > 0; ++c) {
    const int n = covered(p, f, spots[c].first, spots[c].second, g.w, g.h);
    if (n < best_count) best = c, best_count = n;
  }
  g.x = spots[best].first;
  g.y = spots[best].second;
  g.covered = best_count;
  return g;
}

// The panel's frame, with headroom above the data when the legend would
// otherwise cover a curve in every corner and the y range is the data's.
Frame lay_out(const Panel& p, double x0, double y0, double w, double h, Legend* legend) {
  Frame f = frame_of(p, x0, y0, w, h);
  Legend g = place_legend(p, f);
  if (g.covered > 0 && std::isnan(p.y_max) && g.h + 12 < h * 0.6) {
    // Raise the top so the box's band (its height + margins) lies above
    // every data point: the old top maps to h - band pixels.
    const double band = g.h + 12;
    f.yr.hi = f.yr.lo + (f.yr.hi - f.yr.lo) * h / (h - band);
    g = place_legend(p, f);
  }
  if (legend) *legend = g;
  return f;
}

Grid grid_of(bool subtitle, int width_px, int panel_height_px, int columns) {
  Grid g{subtitle ? 68.0 : 50.0, 0, 80, 60, 90, std::max(1, columns), panel_height_px};
  g.cell_w = (width_px - g.left - 20 - (g.columns - 1) * g.hgap) / g.columns;
  return g;
}

}  // namespace aquaservo::plant_sim::detail
