// Pacing: slowing a move's time when the axis cannot follow it.
//
// A profile at the plant-derived limits is faster than a weaker valve can
// go (Kqa x 0.8: 0.08 m/s at full opening against the profile's
// 0.09 m/s). Industrial motion controllers then slow the profile's time
// (feed-rate override): the generator evaluates the plan at a plan time
// tau that advances by s Ts per tick, s <= 1. With r(t) = p(tau(t)),
// tau' = s:
//   v = p' s,   a = p'' s^2 + p' s',   j = p''' s^3 + 3 p'' s s' + p' s''.
// Limits-preserving by construction: s changes (s' != 0) only inside the
// plan's cruise, where p'' = p''' = 0, so there v = p' s <= V,
// a = p' s' and j = p' s''; with |s'| <= D/Ts and |s''| <= 2 D/Ts^2 for
// the rate D below, |a| <= V D/Ts <= A and |j| <= 2 V D/Ts^2 <= J. Outside
// the cruise s is constant, so the reference is the plan scaled in time by
// s: v = s p', a = s^2 p'', j = s^3 p''', all within the limits for s <= 1.
// s' is brought to zero before the cruise's plan time ends, so a stays
// continuous there.
//
// The trigger is the following error r - y along the direction of motion
// (the lag): a valve that cannot follow shows as a growing lag whatever
// the cause (saturation, a weaker valve, a load), while an axis that
// leads (Kqa x 1.2) or follows within the band is never slowed. Pure
// constants and one configure-time function; no state.
#pragma once

#include "aquaservo/core/model.h"
#include "aquaservo/motion/limits.h"

namespace aquaservo::motion {

/// Thresholds and bounds of the time scaling (SI units).
struct Pacing {
  /// Lag (r - y along the motion) above which time slows, metres: 75 % of
  /// the 2 mm following-error bound of issue 10; the lag overshoots the
  /// trigger by ~0.2 mm while s ramps down (Kqa x 0.8: 1.77 mm peak).
  static constexpr float kSlowAboveM = 1.5e-3f;
  /// Lag below which time recovers towards s = 1, metres. Between the two
  /// s holds. On a plant whose Kqa the feedforward overestimates the lag is
  /// proportional to speed (Kqa x 0.8: ~24 ms x v), so this band sets the
  /// paced speed (0.042..0.082 m/s there, cycling), not the valve's full
  /// opening.
  static constexpr float kRecoverBelowM = 1.2e-3f;
  /// Lowest time scale: the move still ends (at 20 % of its planned pace)
  /// when the axis cannot follow at all; the supervisor's following-error
  /// monitor is what stops a broken axis.
  static constexpr float kMinScale = 0.2f;
  /// Fastest change of s per tick: 1 -> 0.8 in 40 ms (at 0.09 m/s a
  /// reference acceleration of 0.45 m/s^2, 5 % of the default limit).
  /// The lag answers s with the closed loop's delay, so the on/off pace
  /// cycles; a slower rate cycles less (0.01: 0.033..0.076 m/s, settling
  /// 870 ms; 0.005: 0.042..0.082 m/s, 833 ms on Kqa x 0.8).
  static constexpr float kMaxRatePerTick = 0.005f;
};

/// Change of s per tick D (s' = D / Ts) for the limits l: the largest up to
/// Pacing::kMaxRatePerTick with V D / Ts <= A and V 2 D / Ts^2 <= J (the
/// scaled cruise's acceleration and jerk; D may reverse in one tick, hence
/// the 2). Main context (one division each), l valid().
constexpr float scale_rate_per_tick(const Limits& l) {
  const float ts = static_cast<float>(core::kControlPeriodS);
  float d = Pacing::kMaxRatePerTick;
  const float by_accel = l.accel_mps2 * ts / l.velocity_mps;
  const float by_jerk = l.jerk_mps3 * ts * ts / (2.0f * l.velocity_mps);
  if (by_accel < d) d = by_accel;
  if (by_jerk < d) d = by_jerk;
  return d;
}

}  // namespace aquaservo::motion
