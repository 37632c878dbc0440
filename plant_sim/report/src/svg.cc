#include "aquaservo/plant_sim/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "svg_layout.h"


namespace aquaservo::plant_sim {
namespace {

using namespace detail;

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

std::string render_svg(const Figure& f) {
  return render_svg(f.title, f.panels, f.layout.width_px, f.layout.panel_height_px, f.layout.columns);
}

}  // namespace aquaservo::plant_sim
