// The one SVG plotter of the tools (aquasim figures, aquabench histograms):
// panels in a grid with axes, ticks, units and a legend placed in the
// panel corner its curves leave free. Host-only.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace aquaservo::plant_sim {

/// One curve or point set. A non-finite point breaks the line.
struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string color = "#1f77b4";
  bool dashed = false;
  bool markers = false;  ///< small dots only, no line
  std::string symbol;    ///< "x", "o", "s" (square), "d" (diamond): drawn at every point
  double symbol_px = 5;  ///< half-size of symbol
  bool line = true;      ///< draw the line (false: symbols only)
  bool legend = true;    ///< list in the legend (entries with equal label and style appear once)
};

/// One set of axes.
struct Panel {
  std::string title;
  std::string x_label;  ///< with unit, e.g. "t [s]"
  std::string y_label;  ///< with unit, e.g. "position [m]"
  std::vector<Series> series;
  double x_min = NAN, x_max = NAN;  ///< fixed x range (zoom; data outside is clipped); NAN: from data
  double y_min = NAN, y_max = NAN;  ///< fixed y range; NAN: from data (within the x range)
  bool log_x = false, log_y = false;  ///< decade axes (values <= 0 are not drawn)
};

/// Renders panels in a grid of `columns` columns (row by row) under a
/// figure title; a title with '\n' gets a second, smaller line (the
/// settings that tell two figures apart).
std::string render_svg(const std::string& title, const std::vector<Panel>& panels,
                       int width_px = 900, int panel_height_px = 240, int columns = 1);

}  // namespace aquaservo::plant_sim
