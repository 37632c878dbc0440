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
  std::string symbol = {};  ///< "x", "o", "s" (square), "d" (diamond): drawn at every point
  double symbol_px = 5;  ///< half-size of symbol
  bool line = true;      ///< draw the line (false: symbols only)
  bool legend = true;    ///< list in the legend (entries with equal label and style appear once)
  bool vertical = false; ///< a vertical line at each x across the whole panel (an event); y unused
  /// Label of the series (every series of that label) each point must lie
  /// on, within kOnCurvePx: a marker on a curve (check_figure verifies it).
  std::string on_curve = {};
};

/// How far, in pixels, a point marked `on_curve` may be from its curve.
inline constexpr double kOnCurvePx = 2.5;

/// One set of axes.
struct Panel {
  std::string title;
  std::string x_label;  ///< with unit, e.g. "t [s]"
  std::string y_label;  ///< with unit, e.g. "position [m]"
  std::vector<Series> series;
  double x_min = NAN, x_max = NAN;  ///< fixed x range (zoom; data outside is clipped); NAN: from data
  double y_min = NAN, y_max = NAN;  ///< fixed y range; NAN: from data (within the x range)
  bool log_x = false, log_y = false;  ///< decade axes (values <= 0 are not drawn)
  /// What a fixed y range cuts off, printed under the panel title, e.g.
  /// "estimate's start transient clipped (peak 8.1 m/s)". A fixed range
  /// that cuts data without saying so is a defect (check_figure).
  std::string clipped = {};
};

/// Size and grid of a figure; render_svg and check_figure share it.
struct FigureLayout {
  int width_px = 900;
  int panel_height_px = 240;
  int columns = 1;
};

/// Renders panels in a grid of `columns` columns (row by row) under a
/// figure title; a title with '\n' gets a second, smaller line (the
/// settings that tell two figures apart).
std::string render_svg(const std::string& title, const std::vector<Panel>& panels,
                       int width_px = 900, int panel_height_px = 240, int columns = 1);

/// What a reader relies on, checked on the figure as render_svg lays it
/// out; one line per defect, empty when none:
/// - the title is not empty (tests also check it names the figure);
/// - every finite point inside a panel's x range lies inside its y range,
///   unless the panel says what it clipped (`clipped`);
/// - every point of a series with `on_curve` lies within kOnCurvePx of a
///   series of that label, and inside the panel;
/// - the legend box covers no drawn point or line of the panel.
std::vector<std::string> check_figure(const std::string& title, const std::vector<Panel>& panels,
                                      const FigureLayout& layout = {});

/// One figure file before rendering: what the tools write and the tests check.
struct Figure {
  std::string name;   ///< file name, e.g. "fig01_root_locus_plant.svg"
  std::string title;  ///< names the figure ("Fig. 1: ..."); '\n' starts the subtitle
  std::vector<Panel> panels;
  FigureLayout layout;
};

/// render_svg with the figure's own layout.
std::string render_svg(const Figure& f);

/// check_figure with the figure's own layout.
std::vector<std::string> check_figure(const Figure& f);

}  // namespace aquaservo::plant_sim
