// The trajectory generator: one reference state per tick from the current
// plan, and online re-targeting.
//
// Time is the integer tick count since the plan's origin; the reference at
// tick k is the plan evaluated at t = k Ts (exact polynomials of the
// segment, no integration drift). The origin of a plan is the next tick:
// from rest the first reference is the start itself with the first jerk
// (whose feedforward starts the plant); mid-move it is the state the old
// plan gives that tick, the state the plant is already being driven to, so
// a new target continues position, velocity and acceleration. From the
// first tick at or after the plan's end the reference is exactly the
// target at rest.
#pragma once

#include <cstdint>

#include "aquaservo/core/feedforward.h"
#include "aquaservo/core/model.h"
#include "aquaservo/motion/plan.h"

namespace aquaservo::motion {

/// S-curve generator. Fixed size, no heap. Not interrupt-safe to share:
/// move_to()/hold() must not preempt step() (the loop masks the tick).
class Generator {
 public:
  /// At rest at position_m, limits l (validated by the caller).
  constexpr explicit Generator(float position_m = 0.0f, Limits l = default_limits())
      : limits_(l) {
    hold(position_m);
  }

  /// Stops where it is told: rest at position_m, no plan (a plain setpoint).
  /// O(1) and without a block copy (the loop may call it from the tick);
  /// the old plan stays in place unused.
  constexpr void hold(float position_m) {
    ref_ = {position_m, 0.0f, 0.0f, 0.0f};
    plan_.target_m = position_m;
    moving_ = false;
  }

  /// New target with new limits. The plan starts from the state the
  /// running plan gives the next tick (the state the feedforward already
  /// drives the plant to), or from rest; the next step() returns that state
  /// with the new plan's jerk. target_m and l validated by the caller.
  /// Main context (~40 plan evaluations), never from the tick.
  constexpr void move_to(float target_m, const Limits& l) {
    core::Reference<float> next = ref_;
    if (moving_) {
      std::int32_t seg = seg_;
      next = sample(tick_ + 1, seg);
    }
    limits_ = l;
    plan_ = plan_move(next.position_m, next.velocity_mps, next.accel_mps2, target_m, l);
    tick_ = -1;
    seg_ = 0;
    moving_ = true;
  }

  /// Next tick's reference: position, velocity and acceleration at the
  /// tick, and the mean jerk over the tick (see sample()). O(1) except for
  /// skipping segments shorter than a tick; no division, no libm.
  /// Interrupt context (the loop's tick).
  constexpr const core::Reference<float>& step() {
    if (!moving_) return ref_;
    ++tick_;
    ref_ = sample(tick_, seg_);
    moving_ = tick_ < plan_.end_tick;
    return ref_;
  }

  /// Last emitted reference.
  constexpr const core::Reference<float>& reference() const { return ref_; }
  /// True while a plan runs (the reference is not yet at rest on target).
  constexpr bool moving() const { return moving_; }
  /// The current plan (for tests and reports).
  constexpr const Plan& plan() const { return plan_; }
  /// Limits of the current plan.
  constexpr const Limits& limits() const { return limits_; }

  /// Control period as float, seconds.
  static constexpr float kTickS = static_cast<float>(core::kControlPeriodS);

 private:
  // The plan at tick (since its origin), from segment seg on (advanced to
  // the segment holding tick); exactly the target at rest from end_tick.
  // The jerk returned is the mean over [t_k, t_k + Ts), what the tick's
  // held feedforward needs: the segment's own jerk, except on a tick a
  // segment boundary (or the end) cuts, where it is (a(t_k+1) - a(t_k))/Ts.
  constexpr core::Reference<float> sample(std::int32_t tick, std::int32_t& seg) const {
    if (tick >= plan_.end_tick) return {plan_.target_m, 0.0f, 0.0f, 0.0f};
    while (tick >= plan_.seg[seg].end_tick) ++seg;
    const Segment& s = plan_.seg[seg];
    const float j = s.jerk_mps3;
    const float dt = static_cast<float>(tick - s.start_tick) * kTickS + s.offset_s;
    core::Reference<float> r{s.p_m + (s.v_mps + (s.a_mps2 * 0.5f + j * dt * (1.0f / 6.0f)) * dt) * dt,
                             s.v_mps + (s.a_mps2 + j * dt * 0.5f) * dt, s.a_mps2 + j * dt, j};
    if (tick + 1 >= s.end_tick) r.jerk_mps3 = (accel_at(tick + 1, seg) - r.accel_mps2) * kTicksPerS;
    return r;
  }

  // Acceleration of the plan at tick, searching from segment seg (a copy).
  constexpr float accel_at(std::int32_t tick, std::int32_t seg) const {
    if (tick >= plan_.end_tick) return 0.0f;
    while (tick >= plan_.seg[seg].end_tick) ++seg;
    const Segment& s = plan_.seg[seg];
    return s.a_mps2 + s.jerk_mps3 * (static_cast<float>(tick - s.start_tick) * kTickS + s.offset_s);
  }

  static constexpr float kTicksPerS = static_cast<float>(1.0 / core::kControlPeriodS);

  Limits limits_;
  Plan plan_{};
  core::Reference<float> ref_{};
  std::int32_t tick_ = 0;
  std::int32_t seg_ = 0;
  bool moving_ = false;
};

}  // namespace aquaservo::motion
