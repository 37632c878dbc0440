// Sliding segments of an identification record (identify_fit.h): cut
// where the estimated velocity changes sign, drop a guard after each cut
// and the stretches too short to fit.
#include <algorithm>
#include <cstddef>

#include "aquaservo/plant_sim/identify_fit.h"

namespace aquaservo::plant_sim {

std::vector<FitSegment> sliding_segments(const std::vector<double>& y, double ts,
                                         const SegmentRule& rule) {
  const std::size_t n = y.size();
  const std::size_t w = static_cast<std::size_t>(std::max(rule.velocity_window_ticks, 1));
  const std::vector<FitSegment> whole{{0, n, 0}};
  if (n < 2 * w + 2) return whole;
  // Sign of the centred-difference velocity; 0 (no motion seen) keeps the
  // previous sign, so a pause is not a reversal.
  std::vector<int> sign(n, 0);
  int last = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t lo = k >= w ? k - w : 0;
    const std::size_t hi = std::min(k + w, n - 1);
    const double v = (y[hi] - y[lo]) / (static_cast<double>(hi - lo) * ts);
    if (v > 0.0) last = 1;
    if (v < 0.0) last = -1;
    sign[k] = last;
  }
  std::vector<FitSegment> segs;
  std::size_t kept = 0;
  const std::size_t guard = static_cast<std::size_t>(std::max(rule.guard_ticks, 0));
  const std::size_t min_len = static_cast<std::size_t>(std::max(rule.min_ticks, 1));
  for (std::size_t s = 0; s < n;) {
    std::size_t e = s;
    while (e < n && sign[e] == sign[s]) ++e;
    // The run [s, e) moves one way; its first guard ticks hold the
    // reversal (or the start from rest) and are left out.
    const std::size_t b = s + guard;
    if (sign[s] != 0 && e > b && e - b >= min_len) {
      segs.push_back({b, e, sign[s]});
      kept += e - b;
    }
    s = e;
  }
  if (static_cast<double>(kept) < rule.min_kept_fraction * static_cast<double>(n)) return whole;
  return segs;
}

}  // namespace aquaservo::plant_sim
