// Jog: the axis moves at a commanded velocity for as long as the master
// keeps sending, as a technician moves it with a hand-held pendant. Built
// on the motion generator (motion/generator.h): a jog is a profiled move
// towards the soft limit in its direction (kLimitMarginM inside it) at the
// jog's speed with the profile's acceleration and jerk, so at the soft
// limit it stops with the profile's deceleration by itself. Released (a
// zero velocity, or no jog frame for the deadman time, the link monitor's
// timeout), it is replaced by a move from the reference's present state
// to the point it stops at with the profile's deceleration
// (stop_distance_m()). Pure: the application plans the moves (main
// context) and counts the deadman in the tick. No heap, no libm.
#pragma once

#include <cstdint>

#include "aquaservo/motion/limits.h"

namespace aquaservo::technician {

/// Accepted jog speeds, m/s (magnitude; the sign is the direction).
struct JogRanges {
  static constexpr float kMinSpeedMps = 1e-3f;  ///< the generator's slowest move
  /// How far inside a soft limit a jog stops, metres: the tracking lag and
  /// sensor noise must not reach the limit (the stroke monitor trips there).
  static constexpr float kLimitMarginM = 5e-4f;
};

/// Why a jog request was refused (the link's detail byte).
enum class JogError : std::uint8_t {
  kOk = 0,
  kSpeed = 1,  ///< |velocity| outside [1 mm/s, the profile's speed limit]
  kRoom = 2,   ///< already at (or past) the soft limit in that direction
};

/// The reason as a phrase (for the host's error line). Pure.
constexpr const char* describe(JogError e) {
  switch (e) {
    case JogError::kOk: return "ok";
    case JogError::kSpeed: return "speed outside [1 mm/s, the motion profile's speed limit]";
    case JogError::kRoom: return "the axis is at the soft limit in that direction";
  }
  return "unknown reason";
}

/// Distance, metres, the jerk-limited profile l needs to stop from speed
/// v_mps (magnitude) at zero acceleration, never short: v^2/(2a) + v a/(2j)
/// exactly when the deceleration reaches a (v >= a^2/j); below that the
/// exact v sqrt(v/j) is bounded by v a/j (sqrt(v/j) <= a/j there), which
/// needs no sqrt. The larger of the two is the exact distance in the first
/// case (there it is the larger) and the bound in the second.
constexpr float stop_distance_m(float v_mps, const motion::Limits& l) {
  const float v = v_mps < 0.0f ? -v_mps : v_mps;
  const float full = v * v / (2.0f * l.accel_mps2) + v * l.accel_mps2 / (2.0f * l.jerk_mps3);
  const float short_ramp = v * l.accel_mps2 / l.jerk_mps3;
  return full > short_ramp ? full : short_ramp;
}

/// Checks a jog at velocity_mps from position_m inside soft limits under
/// profile l. Pure, NaN-proof.
constexpr JogError check_jog(float velocity_mps, float position_m, float soft_min_m, float soft_max_m,
                             const motion::Limits& l) {
  const float v = velocity_mps < 0.0f ? -velocity_mps : velocity_mps;
  if (!(v >= JogRanges::kMinSpeedMps && v <= l.velocity_mps)) return JogError::kSpeed;
  const float target = velocity_mps > 0.0f ? soft_max_m - JogRanges::kLimitMarginM : soft_min_m + JogRanges::kLimitMarginM;
  if (!(velocity_mps > 0.0f ? position_m < target : position_m > target)) return JogError::kRoom;
  return JogError::kOk;
}

/// The target of a jog in velocity_mps's direction. Pure.
constexpr float jog_target_m(float velocity_mps, float soft_min_m, float soft_max_m) {
  return velocity_mps > 0.0f ? soft_max_m - JogRanges::kLimitMarginM : soft_min_m + JogRanges::kLimitMarginM;
}

/// The deadman: ticks since the master's last jog frame.
class JogDeadman {
 public:
  /// A jog started or refreshed: timeout_ticks without a frame releases it.
  constexpr void heard(std::uint32_t timeout_ticks) {
    active_ = true;
    silent_ticks_ = 0;
    timeout_ticks_ = timeout_ticks;
  }
  /// One supervised tick (tick context).
  constexpr void tick() {
    if (active_ && silent_ticks_ < timeout_ticks_) ++silent_ticks_;
  }
  /// True when the master has been silent for the timeout (main context
  /// then plans the stop and calls release()).
  constexpr bool due() const { return active_ && silent_ticks_ >= timeout_ticks_; }
  /// The jog ended (released, stopped, left ACTIVE).
  constexpr void release() { active_ = false; }
  /// True while a jog runs.
  constexpr bool active() const { return active_; }

 private:
  bool active_ = false;
  std::uint32_t silent_ticks_ = 0;
  std::uint32_t timeout_ticks_ = 0;
};

// The nominal profile (0.09 m/s, 9 m/s^2, 1620 m/s^3): from 20 mm/s (below
// a^2/j = 50 mm/s) the bound 0.02 x 9 / 1620 = 111 um (exact: 70 um); from
// 80 mm/s exactly 356 + 222 um. The deadman releases after its timeout.
static_assert(stop_distance_m(0.02f, motion::Limits{0.09f, 9.0f, 1620.0f}) > 1.11e-4f &&
              stop_distance_m(0.02f, motion::Limits{0.09f, 9.0f, 1620.0f}) < 1.112e-4f);
static_assert(stop_distance_m(0.08f, motion::Limits{0.09f, 9.0f, 1620.0f}) > 5.77e-4f &&
              stop_distance_m(0.08f, motion::Limits{0.09f, 9.0f, 1620.0f}) < 5.79e-4f);
static_assert([] {
  JogDeadman d;
  d.heard(3);
  d.tick();
  d.tick();
  const bool early = d.due();
  d.tick();
  return !early && d.due();
}());

}  // namespace aquaservo::technician
