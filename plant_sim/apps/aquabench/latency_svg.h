// Latency histogram through the tools' one plotting module (plant_sim/svg.h):
// log latency axis (µs), log count axis, one step line per series re-binned
// onto common bins, the 1 ms deadline as a line and percentile markers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/svg.h"
#include "report.h"

namespace aquaservo::aquabench {

/// One histogram to draw: (lower edge in µs, count) pairs in any binning.
struct LatencySeries {
  std::string name;    ///< legend text
  std::string colour;  ///< SVG colour, e.g. "#1f77b4"
  std::vector<std::pair<double, std::uint64_t>> bins;  ///< (lower edge µs, samples)
  Percentiles marks{};  ///< p50, p99, p99.9 and max are marked on the curve
};

/// The series re-binned onto common log-spaced bins (20 per decade) with
/// decade axes, units, the 1 ms deadline and a legend, as a figure.
plant_sim::Figure latency_histogram_figure(const std::vector<LatencySeries>& series,
                                           const std::string& title);

/// latency_histogram_figure rendered to SVG text.
std::string latency_histogram_svg(const std::vector<LatencySeries>& series,
                                  const std::string& title);

/// What a jitter run was, for its figure's title.
struct JitterRun {
  int seconds = 0;
  int priority = 0;      ///< requested SCHED_FIFO priority (0: SCHED_OTHER asked)
  int cpu = -1;          ///< requested CPU, -1 = any
  bool fifo = false;     ///< SCHED_FIFO was granted
  bool pinned = false;   ///< the thread was pinned to `cpu`
  std::string machine;   ///< describe(this_machine())
};

/// The title from the run's own settings and what it was granted, e.g.
/// "Wake-up latency at 1 kHz, 10 s, SCHED_FIFO 80, pinned to CPU 1" over
/// the machine line; two runs of different settings never share a title.
std::string jitter_title(const JitterRun& r);

}  // namespace aquaservo::aquabench
