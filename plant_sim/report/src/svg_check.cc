// check_figure: what a reader relies on, on the renderer's own layout.
#include <algorithm>
#include <cmath>

#include "aquaservo/plant_sim/svg.h"
#include "svg_layout.h"

namespace aquaservo::plant_sim {
namespace {

using namespace detail;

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

std::vector<std::string> check_figure(const Figure& f) { return check_figure(f.title, f.panels, f.layout); }

}  // namespace aquaservo::plant_sim
