// Runs Debian's cyclictest (package rt-tests) with the loop's settings and
// reads its latency histogram, for the side-by-side comparison.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "report.h"

namespace aquaservo::aquabench {

/// Histogram bins cyclictest is asked for: 1 us each up to 10 ms.
inline constexpr int kCyclictestBinsUs = 10000;

/// One cyclictest run's latency record.
struct CyclictestResult {
  std::string command;               ///< the command line that ran
  std::vector<std::uint64_t> bins;   ///< bins[i]: samples with latency in [i, i+1) us
  std::uint64_t overflow = 0;        ///< samples at or above kCyclictestBinsUs
  std::uint64_t count = 0;           ///< all samples
  double min_us = 0;                 ///< cyclictest's own min
  double max_us = 0;                 ///< cyclictest's own max
};

/// Full path of cyclictest on PATH, or empty.
std::string find_cyclictest();

/// Runs `cyclictest -m [-n] -i1000 -p P [-a C] -D N -q -h 10000` (-n only
/// where this rt-tests version still has it: since 2.x clock_nanosleep is
/// its only mode). cpu < 0 omits -a. On false, why holds one line.
bool run_cyclictest(const std::string& exe, int priority, int cpu, int seconds,
                    CyclictestResult& out, std::string& why);

/// Percentiles from the histogram, in us; overflow samples rank at max.
Percentiles percentiles(const CyclictestResult& r);

}  // namespace aquaservo::aquabench
