// Planning a jerk-limited (S-curve) move from any state the generator
// produced to a target at rest.
//
// A plan is at most seven constant-jerk segments:
//   change velocity from (v0, a0) to a peak vp  (3 segments: jerk, hold, jerk)
//   cruise at vp                                (1 segment, jerk 0)
//   change velocity from (vp, 0) to 0           (3 segments)
// Each velocity change is the time-optimal one under the acceleration and
// jerk limits (bang-zero-bang in jerk). vp is the largest peak, up to the
// velocity limit, whose two changes fit the distance; when the limit is
// reached the cruise covers the rest. From rest this is the classical
// seven-segment profile, the time-optimal rest-to-rest move under the three
// limits. From a moving state (re-targeting) it is the same structure
// continued from (v0, a0): continuous in position, velocity and
// acceleration and within the limits; when the target lies behind the
// stopping point, vp is negative relative to the current motion and the
// plan stops and reverses in one continuous profile. See docs/design.md for
// when this is and is not time-optimal.
//
// Pure, allocation-free, no libm (square root by Newton iteration). Planning
// runs when a target arrives (main context), not in the 1 kHz step.
#pragma once

#include <cstdint>

#include "aquaservo/core/feedforward.h"
#include "aquaservo/core/model.h"
#include "aquaservo/motion/limits.h"

namespace aquaservo::motion {

/// One constant-jerk piece: its start time and start state. The start
/// time is split into the first tick at or after it and the offset from the
/// segment's start to that tick, so the step computes segment-local time
/// from an integer difference (no loss of float precision late in a move).
struct Segment {
  std::int32_t start_tick;  ///< first tick (since the plan's origin) in this segment or later
  std::int32_t end_tick;    ///< start_tick of the next segment (the plan's end_tick for the last)
  float offset_s;  ///< start_tick Ts minus the segment's start time, in [0, Ts)
  float p_m;       ///< position at the segment's start
  float v_mps;     ///< velocity at start_s
  float a_mps2;    ///< acceleration at start_s
  float jerk_mps3; ///< constant over the segment
  /// Mean jerk over the segment's last tick [t, t + Ts), which the segment's
  /// end cuts: (a(t + Ts) - a(t)) / Ts, computed at plan time with the very
  /// float operations the tick would use, so the tick only loads it.
  float last_jerk_mps3;
};

/// Reference of segment s at dt_s seconds of plan time after its start:
/// position, velocity, acceleration and the segment's jerk. The one
/// polynomial every evaluation of a segment goes through (segment_at(),
/// the generator's scaled path), so their float operations are the same.
constexpr core::Reference<float> segment_at_time(const Segment& s, float dt_s) {
  const float j = s.jerk_mps3, dt = dt_s;
  return {s.p_m + (s.v_mps + (s.a_mps2 * 0.5f + j * dt * (1.0f / 6.0f)) * dt) * dt,
          s.v_mps + (s.a_mps2 + j * dt * 0.5f) * dt, s.a_mps2 + j * dt, j};
}

/// Reference of segment s at tick (since the plan's origin, inside the
/// segment): segment_at_time() at the tick. The generator's tick and the
/// plan's boundary jerks both evaluate through this, so their float
/// operations are the same.
constexpr core::Reference<float> segment_at(const Segment& s, std::int32_t tick) {
  return segment_at_time(s, static_cast<float>(tick - s.start_tick) * static_cast<float>(core::kControlPeriodS) +
                                s.offset_s);
}

/// A planned move: segments in time order, then rest at target_m.
struct Plan {
  static constexpr int kMaxSegments = 7;
  /// The integer tick's view (first: the tick's loads use short offsets):
  /// the segments that hold at least one tick, in order, then a rest
  /// segment at target_m from end_tick on. A shorter segment's effect is in
  /// its predecessor's last_jerk_mps3, so the tick moves on by at most one
  /// segment and finds the end by that same test.
  Segment ticked[kMaxSegments + 1];
  Segment seg[kMaxSegments];    ///< all count segments (the scaled path's float time walks these)
  float piece_s[kMaxSegments];  ///< length of each of seg, seconds of plan time
  std::int32_t count;     ///< segments used, 0 when already at the target at rest
  std::int32_t ticked_count;  ///< segments in ticked before its rest segment
  std::int32_t end_tick;  ///< first tick at or after the end: the target at rest from here
  float duration_s;       ///< end of the last segment, seconds since the origin
  float target_m;      ///< final position, exact
  float direction;        ///< +1 or -1: the sign of the velocity over the cruise (and the peak)
  std::int32_t cruise;        ///< index of the cruise in ticked, -1 when none holds a tick
  std::int32_t cruise_piece;  ///< index of the cruise in seg, -1 when the plan has none
};

/// Period of the tick the plan is sampled at, seconds.
inline constexpr double kPlanTickS = core::kControlPeriodS;

/// First tick at or after t_s >= 0 (no libm: truncation, then one step up).
constexpr std::int32_t tick_at_or_after(double t_s) {
  const double x = t_s / kPlanTickS;
  std::int32_t n = static_cast<std::int32_t>(x);
  if (static_cast<double>(n) < x) ++n;
  return n;
}

/// Square root for x >= 0 (0 for x <= 0 or NaN): Newton from a power-of-two
/// guess, ~6 significant digits per two steps; accurate to float rounding.
constexpr float sqrt_newton(float x) {
  if (!(x > 0.0f)) return 0.0f;
  float g = 1.0f;
  while (g * g > 4.0f * x) g *= 0.5f;  // bring the guess within 2x of sqrt(x)
  while (g * g < 0.25f * x) g *= 2.0f;
  for (int i = 0; i < 6; ++i) g = 0.5f * (g + x / g);
  return g;
}

namespace detail {

/// Duration and jerk of one piece.
struct Piece {
  float duration_s;
  float jerk_mps3;
};

/// State while integrating pieces (displacement relative to the origin).
struct Kin {
  float d_m, v_mps, a_mps2;
};

/// Advances k over one piece exactly (constant jerk).
constexpr Kin advance(Kin k, Piece p) {
  const float t = p.duration_s, j = p.jerk_mps3;
  return {k.d_m + k.v_mps * t + k.a_mps2 * t * t * 0.5f + j * t * t * t * (1.0f / 6.0f),
          k.v_mps + k.a_mps2 * t + j * t * t * 0.5f, k.a_mps2 + j * t};
}

/// Time-optimal change from (v0, a0) to (v1, 0) under amax, jmax: jerk
/// s*jmax to the peak acceleration s*ap, hold, jerk -s*jmax to zero.
/// |a0| <= amax is assumed (the generator's own state).
[[gnu::noinline]] constexpr void velocity_change(float v0, float a0, float v1, float amax, float jmax,
                               Piece out[3]) {
  const float a0_abs = a0 < 0.0f ? -a0 : a0;
  // Velocity reached by bringing a straight to zero: decides the direction.
  const float v_zero_a = v0 + a0 * a0_abs / (2.0f * jmax);
  const float s = v1 >= v_zero_a ? 1.0f : -1.0f;
  const float as = s * a0, dv = s * (v1 - v0);
  float ap = sqrt_newton((2.0f * jmax * dv + as * as) * 0.5f);
  float hold = 0.0f;
  if (ap > amax) {
    ap = amax;
    hold = (dv - (2.0f * amax * amax - as * as) / (2.0f * jmax)) / amax;
    if (hold < 0.0f) hold = 0.0f;
  }
  if (ap < as) ap = as;  // rounding only: never a jerk against the direction
  out[0] = {(ap - as) / jmax, s * jmax};
  out[1] = {hold, 0.0f};
  out[2] = {ap / jmax, -s * jmax};
}

/// Displacement, in the mirrored frame, of the plan with peak vp (no cruise).
[[gnu::noinline]] constexpr float two_change_distance(float v0, float a0, float vp, const Limits& l) {
  Piece pc[6];
  velocity_change(v0, a0, vp, l.accel_mps2, l.jerk_mps3, pc);
  velocity_change(vp, 0.0f, 0.0f, l.accel_mps2, l.jerk_mps3, pc + 3);
  Kin k{0.0f, v0, a0};
  for (const Piece& p : pc) k = advance(k, p);
  return k.d_m;
}

}  // namespace detail

/// Out of line (noinline): planning is rare and its bisection would
/// otherwise be unrolled into every caller's flash.
/// Plans from state (p0, v0, a0) to rest at target under limits l (which
/// must be valid(); the state must satisfy |v0| <= l.velocity_mps and
/// |a0| <= l.accel_mps2, true of any state the generator produced). Bisection
/// for the peak: ~40 evaluations, main context only.
[[gnu::noinline]] constexpr Plan plan_move(float p0, float v0, float a0, float target, const Limits& l) {
  using detail::Piece;
  Plan plan{};
  plan.target_m = target;
  plan.cruise = -1;
  plan.cruise_piece = -1;
  Piece stop[3];
  detail::velocity_change(v0, a0, 0.0f, l.accel_mps2, l.jerk_mps3, stop);
  detail::Kin ks{0.0f, v0, a0};
  for (const Piece& p : stop) ks = detail::advance(ks, p);
  const float s = target - p0 >= ks.d_m ? 1.0f : -1.0f;  // direction beyond the stopping point
  // Mirrored frame: the target lies ahead, at distance dist.
  const float vm = s * v0, am = s * a0, dist = s * (target - p0);
  plan.direction = s;

  float vp = l.velocity_mps, cruise_s = 0.0f;
  const float d_max = detail::two_change_distance(vm, am, vp, l);
  if (d_max <= dist) {
    cruise_s = (dist - d_max) / vp;
  } else {
    float lo = 0.0f, hi = vp;  // d(lo) <= dist < d(hi)
    for (int i = 0; i < 48 && hi - lo > 0.0f; ++i) {
      const float mid = 0.5f * (lo + hi);
      if (mid <= lo || mid >= hi) break;  // float resolution reached
      if (detail::two_change_distance(vm, am, mid, l) <= dist) lo = mid; else hi = mid;
    }
    vp = lo;
    // The residual of the bisection becomes a cruise of a few nanoseconds,
    // so the pieces end on the target (to rounding) and the snap at the end
    // is below float resolution.
    const float d_lo = detail::two_change_distance(vm, am, lo, l);
    if (lo > 0.0f && dist > d_lo) cruise_s = (dist - d_lo) / lo;
  }

  Piece pc[7];
  detail::velocity_change(vm, am, vp, l.accel_mps2, l.jerk_mps3, pc);
  pc[3] = {cruise_s, 0.0f};
  detail::velocity_change(vp, 0.0f, 0.0f, l.accel_mps2, l.jerk_mps3, pc + 4);

  detail::Kin k{0.0f, v0, a0};  // real frame from here on
  // Start times are summed in double: a float sum would drift by its
  // rounding against the states, which advance() computes per piece.
  double t = 0.0;
  std::int32_t n = 0;
  for (int i = 0; i < 7; ++i) {
    const Piece& p = pc[i];
    if (p.duration_s > 0.0f) {
      const Piece real{p.duration_s, s * p.jerk_mps3};
      const std::int32_t tick = tick_at_or_after(t);
      if (i == 3) plan.cruise_piece = n;
      plan.piece_s[n] = p.duration_s;
      plan.seg[n++] = {tick, 0, static_cast<float>(static_cast<double>(tick) * kPlanTickS - t),
                       p0 + k.d_m, k.v_mps, k.a_mps2, real.jerk_mps3, real.jerk_mps3};
      k = detail::advance(k, real);
      t += static_cast<double>(p.duration_s);
    }
    // The first change ends at (s vp, 0) by construction: drop the rounding
    // left in a, which a long cruise would otherwise integrate into v.
    if (i == 2) k = {k.d_m, s * vp, 0.0f};
  }
  plan.count = n;
  plan.end_tick = tick_at_or_after(t);
  for (std::int32_t i = 0; i < n; ++i)
    plan.seg[i].end_tick = i + 1 < n ? plan.seg[i + 1].start_tick : plan.end_tick;
  // The tick a segment's end cuts holds one command over two jerks: its
  // mean jerk is (a(t_k + Ts) - a(t_k)) / Ts, with a(t_k + Ts) from the
  // segment holding the next tick (0 at and after the end).
  constexpr float kTicksPerS = static_cast<float>(1.0 / kPlanTickS);
  std::int32_t m = 0;
  for (std::int32_t i = 0; i < n; ++i) {
    Segment& sg = plan.seg[i];
    if (sg.end_tick <= sg.start_tick) continue;  // no tick inside: never evaluated
    const std::int32_t next = sg.end_tick;
    float a_next = 0.0f;
    if (next < plan.end_tick) {
      std::int32_t h = i + 1;
      while (next >= plan.seg[h].end_tick) ++h;
      a_next = segment_at(plan.seg[h], next).accel_mps2;
    }
    sg.last_jerk_mps3 = (a_next - segment_at(sg, next - 1).accel_mps2) * kTicksPerS;
    if (i == plan.cruise_piece) plan.cruise = m;
    plan.ticked[m++] = sg;
  }
  plan.ticked_count = m;
  plan.ticked[m] = {plan.end_tick, INT32_MAX, 0.0f, target, 0.0f, 0.0f, 0.0f, 0.0f};
  plan.duration_s = static_cast<float>(t);
  return plan;
}

}  // namespace aquaservo::motion
