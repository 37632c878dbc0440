// Internal to the SVG renderer: where panels, axes and legends go. One
// layout for drawing (svg.cc) and for checking (svg_check.cc), so a check
// sees exactly what is drawn.
#pragma once

#include <string>
#include <vector>

#include "aquaservo/plant_sim/svg.h"

namespace aquaservo::plant_sim::detail {

/// An axis range, in axis coordinates (log10 on a decade axis).
struct Range {
  double lo, hi;
};

/// A number for an attribute or a tick label (%.6g).
std::string num(double v);

/// A tick spacing of 1, 2 or 5 times a power of ten giving about 6 ticks.
double tick_step(double span);

/// Axis coordinate of a value: itself, or log10 on a decade axis.
double axis_value(double v, bool log);

/// A panel's plot area in px and its ranges.
struct Frame {
  double x0, y0, w, h;
  Range xr, yr;  // in axis coordinates
  bool log_x, log_y;
  double px(double x) const { return x0 + (axis_value(x, log_x) - xr.lo) / (xr.hi - xr.lo) * w; }
  double py(double y) const { return y0 + h - (axis_value(y, log_y) - yr.lo) / (yr.hi - yr.lo) * h; }
};

/// The data's range (within a fixed x range), padded, or the fixed range.
Frame frame_of(const Panel& p, double x0, double y0, double w, double h);

/// Two series that share one legend entry.
bool same_entry(const Series& a, const Series& b);

/// How many of the panel's drawn points (segments sampled every few px)
/// fall inside the box.
int covered(const Panel& p, const Frame& f, double bx, double by, double bw, double bh);

/// The legend box and its entries.
struct Legend {
  std::vector<const Series*> entries;
  double x = 0, y = 0, w = 0, h = 0;
  int covered = 0;  // drawn points under the box
};

/// The legend's entries and the spot its box covers least: a corner (top
/// right first on ties), else a place along the top or bottom edge.
Legend place_legend(const Panel& p, const Frame& f);

/// The panel's frame, with headroom above the data when the legend would
/// otherwise cover a curve wherever it goes and the y range is the data's.
Frame lay_out(const Panel& p, double x0, double y0, double w, double h, Legend* legend);

/// Where render_svg puts each panel.
struct Grid {
  double top, cell_w, left = 80, gap = 60, hgap = 90;
  int columns, panel_h;
  double x0(std::size_t i) const { return left + static_cast<double>(i % columns) * (cell_w + hgap); }
  double y0(std::size_t i) const { return top + static_cast<double>(i / columns) * (panel_h + gap); }
};

/// The grid of a figure with or without a subtitle line.
Grid grid_of(bool subtitle, int width_px, int panel_height_px, int columns);

}  // namespace aquaservo::plant_sim::detail
