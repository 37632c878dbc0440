// Latency histogram as a self-contained SVG: log latency axis (us), log
// count axis, one step line per series, so the loop's record and
// cyclictest's lie on the same bins.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace aquaservo::aquabench {

/// One histogram to draw: (lower edge in us, count) pairs in any binning.
struct LatencySeries {
  std::string name;    ///< legend text
  std::string colour;  ///< SVG colour, e.g. "#1f77b4"
  std::vector<std::pair<double, std::uint64_t>> bins;  ///< (lower edge us, samples)
};

/// Renders the series re-binned onto common log-spaced bins (20 per
/// decade) with axes, decade ticks, units and a legend.
std::string latency_histogram_svg(const std::vector<LatencySeries>& series,
                                  const std::string& title);

}  // namespace aquaservo::aquabench
