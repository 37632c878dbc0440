// The trajectory generator: one reference state per tick from the current
// plan, and online re-targeting.
//
// Time is the integer tick count since the plan's origin; the reference at
// tick k is the plan evaluated at t = k Ts (exact polynomials of the
// segment, no integration drift). The origin of a plan is the last tick the
// generator emitted, whose state the plan starts from, so a new target
// mid-move continues position, velocity and acceleration. From the first
// tick at or after the plan's end the reference is exactly the target at
// rest.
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
  constexpr void hold(float position_m) {
    ref_ = {position_m, 0.0f, 0.0f, 0.0f};
    plan_ = Plan{};
    plan_.target_m = position_m;
    moving_ = false;
  }

  /// New target with new limits, planned from the last emitted state.
  /// target_m and l validated by the caller. Main context (~40 plan
  /// evaluations), never from the tick.
  constexpr void move_to(float target_m, const Limits& l) {
    limits_ = l;
    plan_ = plan_move(ref_.position_m, ref_.velocity_mps, ref_.accel_mps2, target_m, l);
    tick_ = 0;
    seg_ = 0;
    moving_ = true;
  }

  /// Next tick's reference. O(1) except for skipping segments shorter than
  /// a tick; no division, no libm. Interrupt context (the loop's tick).
  constexpr const core::Reference<float>& step() {
    if (!moving_) return ref_;
    ++tick_;
    if (tick_ >= plan_.end_tick) {
      ref_ = {plan_.target_m, 0.0f, 0.0f, 0.0f};  // exact final position
      moving_ = false;
      return ref_;
    }
    while (seg_ + 1 < plan_.count && tick_ >= plan_.seg[seg_ + 1].start_tick) ++seg_;
    const Segment& s = plan_.seg[seg_];
    const float dt = static_cast<float>(tick_ - s.start_tick) * kTickS + s.offset_s;
    const float j = s.jerk_mps3;
    ref_.accel_mps2 = s.a_mps2 + j * dt;
    ref_.velocity_mps = s.v_mps + (s.a_mps2 + j * dt * 0.5f) * dt;
    ref_.position_m = s.p_m + (s.v_mps + (s.a_mps2 * 0.5f + j * dt * (1.0f / 6.0f)) * dt) * dt;
    ref_.jerk_mps3 = j;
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
  Limits limits_;
  Plan plan_{};
  core::Reference<float> ref_{};
  std::int32_t tick_ = 0;
  std::int32_t seg_ = 0;
  bool moving_ = false;
};

}  // namespace aquaservo::motion
