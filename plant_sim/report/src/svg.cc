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
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double x = axis_value(s.x[i], p.log_x), y = axis_value(s.y[i], p.log_y);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      if (!std::isnan(p.x_min) && s.x[i] < p.x_min) continue;
      if (!std::isnan(p.x_max) && s.x[i] > p.x_max) continue;
      xlo = std::min(xlo, x); xhi = std::max(xhi, x);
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
    << "' text-anchor='middle' font-size='13' font-weight='bold'>" << escape(p.title) << "</text>\n";
  for (int axis = 0; axis < 2; ++axis) {
    const Range r = axis == 0 ? f.xr : f.yr;
    const bool log = axis == 0 ? f.log_x : f.log_y;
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

void draw_legend(std::ostringstream& o, const Panel& p, const Frame& f) {
  std::vector<const Series*> entries;
  for (const Series& s : p.series) {
    if (!s.legend || s.label.empty()) continue;
    bool seen = false;
    for (const Series* e : entries) seen = seen || same_entry(*e, s);
    if (!seen) entries.push_back(&s);
  }
  if (entries.empty()) return;
  std::size_t longest = 0;
  for (const Series* e : entries) longest = std::max(longest, e->label.size());
  const double bw = 40 + 6.2 * static_cast<double>(longest), bh = 8 + 15.0 * entries.size();
  const double m = 6;
  const double corners[4][2] = {{f.x0 + f.w - bw - m, f.y0 + m},  // top right first on ties
                                {f.x0 + m, f.y0 + m},
                                {f.x0 + f.w - bw - m, f.y0 + f.h - bh - m},
                                {f.x0 + m, f.y0 + f.h - bh - m}};
  int best = 0, best_count = covered(p, f, corners[0][0], corners[0][1], bw, bh);
  for (int c = 1; c < 4 && best_count > 0; ++c) {
    const int n = covered(p, f, corners[c][0], corners[c][1], bw, bh);
    if (n < best_count) best = c, best_count = n;
  }
  const double bx = corners[best][0], by = corners[best][1];
  o << "<rect x='" << num(bx) << "' y='" << num(by) << "' width='" << num(bw) << "' height='" << num(bh)
    << "' fill='white' fill-opacity='0.85' stroke='#bbb'/>\n";
  double ly = by + 15;
  for (const Series* s : entries) {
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
  const Frame f = frame_of(p, x0, y0, w, h);
  draw_axes(o, p, f);
  o << "<clipPath id='c" << id << "'><rect x='" << num(x0) << "' y='" << num(y0) << "' width='" << num(w)
    << "' height='" << num(h) << "'/></clipPath>\n<g clip-path='url(#c" << id << ")'>\n";
  for (const Series& s : p.series) draw_series(o, s, f);
  o << "</g>\n";
  draw_legend(o, p, f);
}

}  // namespace

std::string render_svg(const std::string& title, const std::vector<Panel>& panels, int width_px,
                       int panel_height_px, int columns) {
  columns = std::max(1, columns);
  const std::size_t nl = title.find('\n');
  const std::string head = title.substr(0, nl);
  const std::string sub = nl == std::string::npos ? "" : title.substr(nl + 1);
  const double left = 80, right = 20, top = sub.empty() ? 50 : 68, gap = 60, hgap = 90;
  const double cell_w = (width_px - left - right - (columns - 1) * hgap) / columns;
  const std::size_t rows = (panels.size() + columns - 1) / columns;
  const double height = top + rows * (panel_height_px + gap);
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width_px << "' height='" << num(height)
    << "' font-family='sans-serif'>\n";
  o << "<rect width='100%' height='100%' fill='#fafafa'/>\n";
  o << "<text x='" << width_px / 2 << "' y='24' text-anchor='middle' font-size='16'>" << escape(head)
    << "</text>\n";
  if (!sub.empty())
    o << "<text x='" << width_px / 2 << "' y='43' text-anchor='middle' font-size='12' fill='#333'>"
      << escape(sub) << "</text>\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const std::size_t r = i / columns, c = i % columns;
    draw_panel(o, panels[i], static_cast<int>(i), left + c * (cell_w + hgap),
               top + r * (panel_height_px + gap), cell_w, panel_height_px);
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace aquaservo::plant_sim
