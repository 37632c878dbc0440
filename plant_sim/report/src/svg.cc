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

void draw_panel(std::ostringstream& o, const Panel& p, double x0, double y0, double w, double h) {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (const Series& s : p.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xlo = std::min(xlo, s.x[i]); xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]); yhi = std::max(yhi, s.y[i]);
    }
  if (!std::isfinite(xlo)) { xlo = 0; xhi = 1; ylo = 0; yhi = 1; }
  const Range xr = padded(xlo, xhi), yr = padded(ylo, yhi);
  auto px = [&](double x) { return x0 + (x - xr.lo) / (xr.hi - xr.lo) * w; };
  auto py = [&](double y) { return y0 + h - (y - yr.lo) / (yr.hi - yr.lo) * h; };

  o << "<rect x='" << num(x0) << "' y='" << num(y0) << "' width='" << num(w) << "' height='"
    << num(h) << "' fill='white' stroke='#444'/>\n";
  o << "<text x='" << num(x0 + w / 2) << "' y='" << num(y0 - 8)
    << "' text-anchor='middle' font-size='13' font-weight='bold'>" << escape(p.title) << "</text>\n";
  for (int axis = 0; axis < 2; ++axis) {
    const Range r = axis == 0 ? xr : yr;
    const double step = tick_step(r.hi - r.lo);
    for (double t = std::ceil(r.lo / step) * step; t <= r.hi; t += step) {
      const double v = std::fabs(t) < step * 1e-9 ? 0.0 : t;
      if (axis == 0) {
        o << "<line x1='" << num(px(v)) << "' y1='" << num(y0) << "' x2='" << num(px(v))
          << "' y2='" << num(y0 + h) << "' stroke='#ddd'/>\n";
        o << "<text x='" << num(px(v)) << "' y='" << num(y0 + h + 14)
          << "' text-anchor='middle' font-size='10'>" << num(v) << "</text>\n";
      } else {
        o << "<line x1='" << num(x0) << "' y1='" << num(py(v)) << "' x2='" << num(x0 + w)
          << "' y2='" << num(py(v)) << "' stroke='#ddd'/>\n";
        o << "<text x='" << num(x0 - 4) << "' y='" << num(py(v) + 3)
          << "' text-anchor='end' font-size='10'>" << num(v) << "</text>\n";
      }
    }
  }
  o << "<text x='" << num(x0 + w / 2) << "' y='" << num(y0 + h + 30)
    << "' text-anchor='middle' font-size='11'>" << escape(p.x_label) << "</text>\n";
  o << "<text transform='translate(" << num(x0 - 58) << "," << num(y0 + h / 2)
    << ") rotate(-90)' text-anchor='middle' font-size='11'>" << escape(p.y_label) << "</text>\n";

  for (const Series& s : p.series) {
    if (s.markers) {
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          o << "<circle cx='" << num(px(s.x[i])) << "' cy='" << num(py(s.y[i]))
            << "' r='1.6' fill='" << s.color << "'/>\n";
      continue;
    }
    o << "<polyline fill='none' stroke='" << s.color << "' stroke-width='1.4'"
      << (s.dashed ? " stroke-dasharray='5,3'" : "") << " points='";
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        o << num(px(s.x[i])) << ',' << num(py(s.y[i])) << ' ';
    o << "'/>\n";
  }
  double ly = y0 + 14;
  for (const Series& s : p.series) {
    const double lx = x0 + w - 260;
    o << "<line x1='" << num(lx) << "' y1='" << num(ly - 4) << "' x2='" << num(lx + 22)
      << "' y2='" << num(ly - 4) << "' stroke='" << s.color << "' stroke-width='2'"
      << (s.dashed ? " stroke-dasharray='5,3'" : "") << "/>\n";
    o << "<text x='" << num(lx + 28) << "' y='" << num(ly) << "' font-size='11'>"
      << escape(s.label) << "</text>\n";
    ly += 15;
  }
}

}  // namespace

std::string render_svg(const std::string& title, const std::vector<Panel>& panels, int width_px,
                       int panel_height_px) {
  const double left = 80, right = 20, top = 50, gap = 60;
  const double plot_w = width_px - left - right;
  const double height = top + panels.size() * (panel_height_px + gap);
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width_px << "' height='"
    << num(height) << "' font-family='sans-serif'>\n";
  o << "<rect width='100%' height='100%' fill='#fafafa'/>\n";
  o << "<text x='" << width_px / 2 << "' y='24' text-anchor='middle' font-size='16'>"
    << escape(title) << "</text>\n";
  for (std::size_t i = 0; i < panels.size(); ++i)
    draw_panel(o, panels[i], left, top + i * (panel_height_px + gap), plot_w, panel_height_px);
  o << "</svg>\n";
  return o.str();
}

}  // namespace aquaservo::plant_sim
