// Latency histogram through the tools' one plotting module (plant_sim/svg.h):
// log latency axis (µs), log count axis, one step line per series re-binned
// onto common bins, the 1 ms deadline as a line and percentile markers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "report.h"

namespace aquaservo::aquabench {

/// One histogram to draw: (lower edge in µs, count) pairs in any binning.
struct LatencySeries {
  std::string name;    ///< legend text
  std::string colour;  ///< SVG colour, e.g. "#1f77b4"
  std::vector<std::pair<double, std::uint64_t>> bins;  ///< (lower edge µs, samples)
  Percentiles marks{};  ///< p50, p99, p99.9 and max are marked on the curve
};

/// Renders the series re-binned onto common log-spaced bins (20 per
/// decade) with decade axes, units, the 1 ms deadline and a legend.
std::string latency_histogram_svg(const std::vector<LatencySeries>& series,
                                  const std::string& title);

}  // namespace aquaservo::aquabench
