// Summaries and JSON fragments shared by the aquabench commands. Keys are
// stable (docs/timing.md lists them) so runs can be compared later.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquaservo/timing/deviation_histogram.h"
#include "aquaservo/timing/log_histogram.h"

namespace aquaservo::aquabench {

/// Median and spread of repeated measurements (nearest-rank percentiles).
struct Spread {
  double median;  ///< 50th percentile
  double p10;     ///< 10th percentile
  double p90;     ///< 90th percentile
};

/// Spread of samples (non-empty).
Spread spread_of(std::vector<double> samples);

/// Five-point summary of a latency-like distribution.
struct Percentiles {
  double min;   ///< smallest sample
  double p50;   ///< median
  double p99;   ///< 99th percentile
  double p999;  ///< 99.9th percentile
  double max;   ///< largest sample
};

/// Percentiles of a loop histogram in microseconds; ns_per_unit converts
/// the backend's timestamp units.
Percentiles percentiles_us(const timing::HistogramData<>& h, double ns_per_unit);
/// The same for a histogram binned around a reference (the loop period).
Percentiles percentiles_us(const timing::DeviationHistogramData<>& h, double ns_per_unit);

/// A number as JSON (9 significant digits; null if not finite).
std::string json_number(double v);
/// {"min","p50","p99","p999","max"}.
std::string json_percentiles(const Percentiles& p);
/// {"median","p10","p90"}.
std::string json_spread(const Spread& s);
/// JSON string literal with escapes.
std::string json_string(const std::string& s);

/// The machine a figure was measured on: CPU model (/proc/cpuinfo),
/// online CPUs and kernel release (uname -r).
struct Machine {
  std::string cpu;     ///< "model name" of the first CPU
  int cpus;            ///< online CPUs
  std::string kernel;  ///< uname -r
};
/// Reads the current machine.
Machine this_machine();
/// {"cpu","cpus","kernel"}.
std::string json_machine(const Machine& m);
/// "AMD EPYC, 2 CPUs, kernel 6.1.0".
std::string describe(const Machine& m);

}  // namespace aquaservo::aquabench
