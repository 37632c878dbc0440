// A small SVG line/scatter plotter for aquasim's figures: stacked panels
// with axes, ticks, units and a legend. Host-only.
#pragma once

#include <string>
#include <vector>

namespace aquaservo::plant_sim {

/// One curve or point set.
struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string color = "#1f77b4";
  bool dashed = false;
  bool markers = false;  ///< draw points instead of a line (root loci)
};

/// One set of axes.
struct Panel {
  std::string title;
  std::string x_label;  ///< with unit, e.g. "t [s]"
  std::string y_label;  ///< with unit, e.g. "position [m]"
  std::vector<Series> series;
};

/// Renders panels stacked vertically under a figure title.
std::string render_svg(const std::string& title, const std::vector<Panel>& panels,
                       int width_px = 900, int panel_height_px = 240);

}  // namespace aquaservo::plant_sim
