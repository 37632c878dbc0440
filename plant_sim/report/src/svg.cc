#include "aquaservo/plant_sim/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace aquaservo::plant_sim {
namespace {

struct Range {
  double lo, hi;
};

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A tick spacing of 1, 2 or 5 times a power of ten giving about 6 ticks.
double tick_step(double span) {
  const double raw = span / 6.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

Range padded(double lo, double hi) {
  if (!(hi > lo)) {
    const double pad = std::fabs(lo) > 0 ? std::fabs(lo) * 0.1 : 1.0;
    return {lo - pad, hi + pad};
  }
  const double pad = (hi - lo) * 0.05;
  return {lo - pad, hi + pad};
}

// Axis coordinate of a value: itself, or log10 on a decade axis.
double axis_value(double v, bool log) { return log ? (v > 0 ? std::log10(v) : NAN) : v; }

struct Frame {
  double x0, y0, w, h;
  Range xr, yr;  // in axis coordinates
  bool log_x, log_y;
  double px(double x) const { return x0 + (axis_value(x, log_x) - xr.lo) / (xr.hi - xr.lo) * w; }
  double py(double y) const { return y0 + h - (axis_value(y, log_y) - yr.lo) / (yr.hi - yr.lo) * h; }
};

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

void draw_axes(std::ostringstream& o, const Panel& p, const Frame& f) {
  o << "<rect x='" << num(f.x0) << "' y='" << num(f.y0) << "' width='" << num(f.w) << "' height='"
    << num(f.h) << "' fill='white' stroke='#444'/>\n";
  o << "<text x='" << num(f.x0 + f.w / 2) << "' y='" << num(f.y0 - 8)
    << "' text-anchor='middle' font-size='13' font-weight='bold'>" << escape(p.title);
  if (!p.clipped.empty())
    o << "&#160;<tspan font-size='11' font-weight='normal' font-style='italic'>(" << escape(p.clipped) << ")</tspan>";
  o << "</text>\n";
  for (int axis = 0; axis < 2; ++axis) {
    const Range r = axis == 0 ? f.xr : f.yr;
    const bool log = axis == 0 ? f.log_x : f.log_y;
    // A decade axis of few decades also gets unlabelled lines at 2..9 x 10^n.
    if (log && r.hi - r.lo <= 4)
      for (double d = std::floor(r.lo); d <= r.hi; d += 1)
        for (int m = 2; m <= 9; ++m) {
          const double a = d + std::log10(static_cast<double>(m));
          if (a < r.lo || a > r.hi) continue;
          const double v = std::pow(10.0, a);
          if (axis == 0)
            o << "<line x1='" << num(f.px(v)) << "' y1='" << num(f.y0) << "' x2='" << num(f.px(v)) << "' y2='"
              << num(f.y0 + f.h) << "' stroke='#f0f0f0'/>\n";
          else
            o << "<line x1='" << num(f.x0) << "' y1='" << num(f.py(v)) << "' x2='" << num(f.x0 + f.w)
              << "' y2='" << num(f.py(v)) << "' stroke='#f0f0f0'/>\n";
        }
    const double step = log ? 1.0 : tick_step(r.hi - r.lo);
    for (double t = std::ceil(r.lo / step) * step; t <= r.hi + step * 1e-9; t += step) {
      const double a = std::fabs(t) < step * 1e-9 ? 0.0 : t;
      const double v = log ? std::pow(10.0, a) : a;  // the value the tick stands for
      if (axis == 0) {
        const double x = f.px(v);
        o << "<line x1='" << num(x) << "' y1='" << num(f.y0) << "' x2='" << num(x) << "' y2='"
          << num(f.y0 + f.h) << "' stroke='#ddd'/>\n";
        o << "<text x='" << num(x) << "' y='" << num(f.y0 + f.h + 14)
          << "' text-anchor='middle' font-size='10'>" << num(v) << "</text>\n";
      } else {
        const double y = f.py(v);
        o << "<line x1='" << num(f.x0) << "' y1='" << num(y) << "' x2='" << num(f.x0 + f.w)
          << "' y2='" << num(y) << "' stroke='#ddd'/>\n";
        o << "<text x='" << num(f.x0 - 4) << "' y='" << num(y + 3)
          << "' text-anchor='end' font-size='10'>" << num(v) << "</text>\n";
      }
    }
  }
  o << "<text x='" << num(f.x0 + f.w / 2) << "' y='" << num(f.y0 + f.h + 30)
    << "' text-anchor='middle' font-size='11'>" << escape(p.x_label) << "</text>\n";
  o << "<text transform='translate(" << num(f.x0 - 58) << "," << num(f.y0 + f.h / 2)
    << ") rotate(-90)' text-anchor='middle' font-size='11'>" << escape(p.y_label) << "</text>\n";
}

void draw_symbol(std::ostringstream& o, const std::string& sym, double x, double y, double r,
                 const std::string& color) {
  if (sym == "x") {
    o << "<path d='M" << num(x - r) << "," << num(y - r) << "L" << num(x + r) << "," << num(y + r)
      << "M" << num(x - r) << "," << num(y + r) << "L" << num(x + r) << "," << num(y - r)
      << "' stroke='" << color << "' stroke-width='2.2' fill='none'/>\n";
  } else if (sym == "s") {
    o << "<rect x='" << num(x - r) << "' y='" << num(y - r) << "' width='" << num(2 * r)
      << "' height='" << num(2 * r) << "' fill='" << color << "' stroke='black' stroke-width='0.6'/>\n";
  } else if (sym == "d") {
    o << "<path d='M" << num(x) << "," << num(y - r) << "L" << num(x + r) << "," << num(y) << "L"
      << num(x) << "," << num(y + r) << "L" << num(x - r) << "," << num(y) << "Z' fill='" << color
      << "' stroke='black' stroke-width='0.6'/>\n";
  } else {
    o << "<circle cx='" << num(x) << "' cy='" << num(y) << "' r='" << num(r) << "' fill='" << color
      << "' stroke='black' stroke-width='0.6'/>\n";
  }
}

void draw_series(std::ostringstream& o, const Series& s, const Frame& f) {
  if (s.vertical) {
    for (double x : s.x)
      if (std::isfinite(f.px(x)))
        o << "<line x1='" << num(f.px(x)) << "' y1='" << num(f.y0) << "' x2='" << num(f.px(x)) << "' y2='"
          << num(f.y0 + f.h) << "' stroke='" << s.color << "' stroke-width='1.2'"
          << (s.dashed ? " stroke-dasharray='5,3'" : "") << "/>\n";
    return;
  }
  const std::size_t n = std::min(s.x.size(), s.y.size());
  auto finite = [&](std::size_t i) {
    return std::isfinite(f.px(s.x[i])) && std::isfinite(f.py(s.y[i]));
  };
  if (s.markers) {
    for (std::size_t i = 0; i < n; ++i)
      if (finite(i))
        o << "<circle cx='" << num(f.px(s.x[i])) << "' cy='" << num(f.py(s.y[i])) << "' r='1.6' fill='"
          << s.color << "'/>\n";
    return;
  }
  if (s.line) {
    std::string points;
    auto flush = [&] {
      if (points.find(' ') != points.rfind(' '))  // at least two points
        o << "<polyline fill='none' stroke='" << s.color << "' stroke-width='1.4'"
          << (s.dashed ? " stroke-dasharray='5,3'" : "") << " points='" << points << "'/>\n";
      points.clear();
    };
    for (std::size_t i = 0; i < n; ++i) {
      if (!finite(i)) {
        flush();
        continue;
      }
      points += num(f.px(s.x[i])) + "," + num(f.py(s.y[i])) + " ";
    }
    flush();
  }
  if (!s.symbol.empty())
    for (std::size_t i = 0; i < n; ++i)
      if (finite(i)) draw_symbol(o, s.symbol, f.px(s.x[i]), f.py(s.y[i]), s.symbol_px, s.color);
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

struct Legend {
  std::vector<const Series*> entries;
  double x = 0, y = 0, w = 0, h = 0;
  int covered = 0;  // drawn points under the box
};

// The legend's entries and the spot its box covers least: a corner (top
// right first on ties), else a place along the top or bottom edge.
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

void draw_legend(std::ostringstream& o, const Legend& g) {
  if (g.entries.empty()) return;
  const double bx = g.x, by = g.y;
  o << "<rect x='" << num(bx) << "' y='" << num(by) << "' width='" << num(g.w) << "' height='" << num(g.h)
    << "' fill='white' fill-opacity='0.85' stroke='#bbb'/>\n";
  double ly = by + 15;
  for (const Series* s : g.entries) {
    const double lx = bx + 6;
    if (s->markers || !s->line) {
      draw_symbol(o, s->symbol.empty() ? "o" : s->symbol, lx + 11, ly - 4,
                  s->markers ? 2.5 : std::min(s->symbol_px, 5.0), s->color);
    } else {
      o << "<line x1='" << num(lx) << "' y1='" << num(ly - 4) << "' x2='" << num(lx + 22) << "' y2='"
        << num(ly - 4) << "' stroke='" << s->color << "' stroke-width='2'"
        << (s->dashed ? " stroke-dasharray='5,3'" : "") << "/>\n";
      if (!s->symbol.empty()) draw_symbol(o, s->symbol, lx + 11, ly - 4, std::min(s->symbol_px, 5.0), s->color);
    }
    o << "<text x='" << num(lx + 28) << "' y='" << num(ly) << "' font-size='11'>" << escape(s->label)
      << "</text>\n";
    ly += 15;
  }
}

void draw_panel(std::ostringstream& o, const Panel& p, int id, double x0, double y0, double w, double h) {
  Legend g;
  const Frame f = lay_out(p, x0, y0, w, h, &g);
  draw_axes(o, p, f);
  o << "<clipPath id='c" << id << "'><rect x='" << num(x0) << "' y='" << num(y0) << "' width='" << num(w)
    << "' height='" << num(h) << "'/></clipPath>\n<g clip-path='url(#c" << id << ")'>\n";
  for (const Series& s : p.series) draw_series(o, s, f);
  o << "</g>\n";
  draw_legend(o, g);
}

// Where render_svg puts each panel.
struct Grid {
  double top, cell_w, left = 80, gap = 60, hgap = 90;
  int columns, panel_h;
  double x0(std::size_t i) const { return left + static_cast<double>(i % columns) * (cell_w + hgap); }
  double y0(std::size_t i) const { return top + static_cast<double>(i / columns) * (panel_h + gap); }
};

Grid grid_of(bool subtitle, int width_px, int panel_height_px, int columns) {
  Grid g{subtitle ? 68.0 : 50.0, 0, 80, 60, 90, std::max(1, columns), panel_height_px};
  g.cell_w = (width_px - g.left - 20 - (g.columns - 1) * g.hgap) / g.columns;
  return g;
}

// Distance in px from (x, y) to the segment a-b.
double segment_distance(double x, double y, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(x - ax - t * dx, y - ay - t * dy);
}

// Distance in px from (x, y) to the nearest drawn point or segment of the
// series labelled `label`.
double curve_distance(const Panel& p, const Frame& f, const std::string& label, double x, double y) {
  double best = INFINITY;
  for (const Series& s : p.series) {
    if (s.label != label || s.on_curve == label) continue;
    if (s.vertical) {
      for (double xv : s.x) best = std::min(best, std::fabs(f.px(xv) - x));
      continue;
    }
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      const double ax = f.px(s.x[i]), ay = f.py(s.y[i]);
      if (!std::isfinite(ax) || !std::isfinite(ay)) continue;
      best = std::min(best, std::hypot(x - ax, y - ay));
      if (i + 1 < n && s.line && !s.markers) {
        const double bx = f.px(s.x[i + 1]), by = f.py(s.y[i + 1]);
        if (std::isfinite(bx) && std::isfinite(by)) best = std::min(best, segment_distance(x, y, ax, ay, bx, by));
      }
    }
  }
  return best;
}

void check_panel(const Panel& p, const Frame& f, const Legend& g, std::vector<std::string>& out) {
  const std::string where = "panel '" + p.title + "': ";
  for (const Series& s : p.series) {
    if (s.vertical) continue;
    int outside = 0;
    double worst = 0;
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      const double ax = axis_value(s.x[i], p.log_x), ay = axis_value(s.y[i], p.log_y);
      if (!std::isfinite(ax) || !std::isfinite(ay)) continue;
      if (ax < f.xr.lo || ax > f.xr.hi) continue;  // outside a stated zoom
      if (ay < f.yr.lo || ay > f.yr.hi) ++outside, worst = std::fabs(ay) > std::fabs(worst) ? s.y[i] : worst;
    }
    if (outside > 0 && p.clipped.empty())
      out.push_back(where + std::to_string(outside) + " points of '" + s.label + "' outside the y range [" +
                    num(f.yr.lo) + ", " + num(f.yr.hi) + "] (e.g. " + num(worst) + ") and no clipping stated");
    if (s.on_curve.empty()) continue;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = f.px(s.x[i]), y = f.py(s.y[i]);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      const double d = curve_distance(p, f, s.on_curve, x, y);
      const bool inside = x >= f.x0 && x <= f.x0 + f.w && y >= f.y0 && y <= f.y0 + f.h;
      if (!(d <= kOnCurvePx) || !inside)
        out.push_back(where + "marker '" + s.label + "' at (" + num(s.x[i]) + ", " + num(s.y[i]) + ") is " +
                      (inside ? num(d) + " px off its curve '" + s.on_curve + "'" : std::string("outside the panel")));
    }
  }
  // A curve drawn under another that lies within 1.5 px of it along 80 % of
  // its length cannot be seen, unless the one on top is dashed and it is
  // solid; markers of two series on one spot neither.
  const auto drawn_line = [](const Series& s) { return !s.vertical && s.line && !s.markers && s.x.size() > 1; };
  for (std::size_t a = 0; a < p.series.size(); ++a)
    for (std::size_t b = 0; b < p.series.size(); ++b) {
      const Series& sa = p.series[a];
      const Series& sb = p.series[b];
      if (sa.vertical && sb.vertical && b > a && !(!sa.dashed && sb.dashed))
        for (double xa : sa.x)
          for (double xb : sb.x)
            if (std::fabs(f.px(xa) - f.px(xb)) < 1.5)
              out.push_back(where + "event line '" + sa.label + "' at " + num(xa) + " hides '" + sb.label + "'");
      if (a == b || sa.label == sb.label || sa.label.empty()) continue;
      // Only a dashed curve over a solid one leaves both visible.
      if (drawn_line(sa) && drawn_line(sb) && !(!sa.dashed && sb.dashed) && b > a) {
        int drawn = 0, under = 0;
        for (std::size_t i = 0; i < std::min(sa.x.size(), sa.y.size()); ++i) {
          const double x = f.px(sa.x[i]), y = f.py(sa.y[i]);
          if (!std::isfinite(x) || !std::isfinite(y) || x < f.x0 || x > f.x0 + f.w) continue;
          ++drawn;
          under += curve_distance(p, f, sb.label, x, y) <= 1.5 ? 1 : 0;
        }
        if (drawn > 0 && under >= 0.8 * drawn)  // drawn first, so b covers it
          out.push_back(where + "curve '" + sa.label + "' is hidden under '" + sb.label + "' (" +
                        std::to_string(under) + " of " + std::to_string(drawn) + " points)");
      }
      if (!sa.symbol.empty() && !sb.symbol.empty() && !sa.line && !sb.line && b > a &&
          std::fabs(sa.symbol_px - sb.symbol_px) < 2 && sa.symbol == sb.symbol)
        for (std::size_t i = 0; i < std::min(sa.x.size(), sa.y.size()); ++i)
          for (std::size_t j = 0; j < std::min(sb.x.size(), sb.y.size()); ++j)
            if (std::hypot(f.px(sa.x[i]) - f.px(sb.x[j]), f.py(sa.y[i]) - f.py(sb.y[j])) < sa.symbol_px)
              out.push_back(where + "marker '" + sa.label + "' and '" + sb.label + "' cover each other at (" +
                            num(sa.x[i]) + ", " + num(sa.y[i]) + ")");
    }
  if (g.covered > 0)
    out.push_back(where + "the legend covers " + std::to_string(g.covered) + " drawn points");
}

}  // namespace

std::string render_svg(const std::string& title, const std::vector<Panel>& panels, int width_px,
                       int panel_height_px, int columns) {
  const std::size_t nl = title.find('\n');
  const std::string head = title.substr(0, nl);
  const std::string sub = nl == std::string::npos ? "" : title.substr(nl + 1);
  const Grid grid = grid_of(!sub.empty(), width_px, panel_height_px, columns);
  const std::size_t rows = (panels.size() + grid.columns - 1) / grid.columns;
  const double height = grid.top + static_cast<double>(rows) * (panel_height_px + grid.gap);
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width_px << "' height='" << num(height)
    << "' font-family='sans-serif'>\n";
  o << "<rect width='100%' height='100%' fill='#fafafa'/>\n";
  o << "<text x='" << width_px / 2 << "' y='24' text-anchor='middle' font-size='16'>" << escape(head)
    << "</text>\n";
  if (!sub.empty())
    o << "<text x='" << width_px / 2 << "' y='43' text-anchor='middle' font-size='12' fill='#333'>"
      << escape(sub) << "</text>\n";
  for (std::size_t i = 0; i < panels.size(); ++i)
    draw_panel(o, panels[i], static_cast<int>(i), grid.x0(i), grid.y0(i), grid.cell_w, panel_height_px);
  o << "</svg>\n";
  return o.str();
}

std::vector<std::string> check_figure(const std::string& title, const std::vector<Panel>& panels,
                                      const FigureLayout& layout) {
  std::vector<std::string> out;
  const std::size_t nl = title.find('\n');
  if (title.substr(0, nl).empty()) out.push_back("the figure has no title");
  const Grid grid = grid_of(nl != std::string::npos, layout.width_px, layout.panel_height_px, layout.columns);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    Legend g;
    const Frame f = lay_out(panels[i], grid.x0(i), grid.y0(i), grid.cell_w, layout.panel_height_px, &g);
    check_panel(panels[i], f, g, out);
  }
  return out;
}

std::string render_svg(const Figure& f) {
  return render_svg(f.title, f.panels, f.layout.width_px, f.layout.panel_height_px, f.layout.columns);
}

std::vector<std::string> check_figure(const Figure& f) { return check_figure(f.title, f.panels, f.layout); }

}  // namespace aquaservo::plant_sim
