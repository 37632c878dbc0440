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
//
// Paced (pacing.h): step(measured_m) compares the reference with the
// measured position and, inside the cruise, slows the plan's time while
// the axis lags; once slowed, the rest of the move runs on a float plan
// time (the scaled path). A move that never lags never leaves the integer
// path, whose operations are those of the unpaced generator, bit for bit.
#pragma once

#include <cstdint>

#include "aquaservo/core/feedforward.h"
#include "aquaservo/core/model.h"
#include "aquaservo/motion/pacing.h"
#include "aquaservo/motion/plan.h"

namespace aquaservo::motion {

/// S-curve generator with time scaling. Fixed size, no heap. Not
/// interrupt-safe to share: move_to()/hold() must not preempt step() (the
/// loop masks the tick).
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
    mode_ = Mode::kRest;
  }

  /// New target with new limits. The plan starts from the state the
  /// running plan gives the next tick (the state the feedforward already
  /// drives the plant to, scaled or not), or from rest; the next step()
  /// returns that state with the new plan's jerk, at time scale 1.
  /// target_m and l validated by the caller. Main context (~40 plan
  /// evaluations), never from the tick.
  constexpr void move_to(float target_m, const Limits& l) {
    core::Reference<float> next = ref_;
    if (mode_ == Mode::kPlan) {
      std::int32_t seg = seg_;
      next = sample(tick_ + 1, seg);
    } else if (mode_ != Mode::kRest) {
      next = scaled_next();
    }
    limits_ = l;
    plan_ = plan_move(next.position_m, next.velocity_mps, next.accel_mps2, target_m, l);
    set_pace_constants(scale_rate_per_tick(l));
    tick_ = -1;
    seg_ = 0;
    mode_ = Mode::kPlan;
  }

  /// Next tick's reference, unpaced (the plan at its own time): position,
  /// velocity and acceleration at the tick, and the mean jerk over the
  /// tick. Interrupt context (the loop's tick).
  constexpr const core::Reference<float>& step() { return step(kNoMeasurement); }

  /// Next tick's reference, paced by measured_m, the position the axis
  /// reads at this tick (metres, validated by the caller): inside the
  /// cruise, a lag (r - y along the motion) above Pacing::kSlowAboveM
  /// slows the plan's time from this tick on, below kRecoverBelowM it
  /// recovers towards 1 (pacing.h). O(1) on the integer path (at most one
  /// segment step: Plan::ticked); the scaled path's deceleration walks
  /// the segments by float time, one step per segment. No libm, no
  /// division. Interrupt context (the loop's tick).
  constexpr const core::Reference<float>& step(float measured_m) {
    if (mode_ != Mode::kPlan) return mode_ != Mode::kRest ? step_scaled(measured_m) : ref_;
    ++tick_;
    if (tick_ >= plan_.ticked[seg_].end_tick) {  // each segment holds a tick: one step at most
      if (++seg_ >= plan_.ticked_count) {  // the rest segment: the target exactly, at rest
        ref_ = {plan_.target_m, 0.0f, 0.0f, 0.0f};
        mode_ = Mode::kRest;
        return ref_;
      }
    }
    const Segment& s = plan_.ticked[seg_];
    if (seg_ != plan_.cruise) {
      ref_ = sample_at(tick_, s);
      return ref_;
    }
    // The cruise (a = 0 and jerk +-0 exactly): segment_at()'s polynomial
    // reduces to p + v dt, v, +0 bit for bit, so it is evaluated as that.
    // Lagging with at least two ticks left in it: slow from the next tick
    // on (this tick's reference is the plan's own).
    const float dt = static_cast<float>(tick_ - s.start_tick) * kTickS + s.offset_s;
    ref_ = {s.p_m + s.v_mps * dt, s.v_mps, 0.0f, tick_ + 1 >= s.end_tick ? s.last_jerk_mps3 : s.jerk_mps3};
    if ((ref_.position_m - measured_m) * plan_.direction > Pacing::kSlowAboveM && tick_ + 2 < s.end_tick)
      engage();
    return ref_;
  }

  /// Last emitted reference.
  constexpr const core::Reference<float>& reference() const { return ref_; }
  /// True while a plan runs (the reference is not yet at rest on target).
  constexpr bool moving() const { return mode_ != Mode::kRest; }
  /// True while the running move's time has been slowed (pacing).
  constexpr bool scaled() const { return mode_ > Mode::kPlan; }
  /// Time scale s of the next tick (1 unless scaled()).
  constexpr float time_scale() const {
    if (mode_ == Mode::kAfter) return z_.s;
    return mode_ > Mode::kPlan ? z_.v_mps * pc_.inv_cruise_mps : 1.0f;
  }
  /// The current plan (for tests and reports).
  constexpr const Plan& plan() const { return plan_; }
  /// Limits of the current plan.
  constexpr const Limits& limits() const { return limits_; }

  /// Control period as float, seconds.
  static constexpr float kTickS = static_cast<float>(core::kControlPeriodS);

 private:
  static constexpr float kTicksPerS = static_cast<float>(1.0 / core::kControlPeriodS);
  static constexpr float kNoMeasurement = __builtin_nanf("");  // compares false: never paced

  // State of the scaled path for the next tick. In the cruise: the
  // reference's position and velocity and q = a Ts (the cruise is linear
  // in plan time, so the scaled reference is this state itself). After
  // it: the segment, the plan time since its start and the frozen scale.
  struct Scaled {
    float r_m, v_mps, q_mps;
    std::int32_t seg;
    float dt_s, s, s2, s3, s_ts;
  };

  // Per-move constants of the paced cruise (move_to(), main context).
  struct PaceConstants {
    float slow_q, recover_q;  // q = a Ts when slowing / recovering: -/+ D v_c
    float v_min, v_max;     // kMinScale v_c and v_c
    float guard_m;          // past this (along plan_.direction), s' goes to 0: 3 Ts of plan time before the cruise's end
    float start_m;          // cruise start position
    float inv_cruise_mps;   // 1 / v_c
    float cruise_s;         // cruise duration, plan time
  };

  // What the tick follows: the last reference at rest, the plan at its
  // integer tick, the paced cruise (deciding s), the cruise with s'
  // brought to 0 (waiting for its end), or the segments after it at a
  // frozen s.
  enum class Mode : std::uint8_t { kRest, kPlan, kCruise, kClosing, kAfter };

  // The plan at tick (since its origin), from segment seg on (advanced to
  // the segment holding tick; the rest segment from end_tick). The jerk is
  // the mean over [t_k, t_k + Ts), what the tick's held feedforward needs:
  // the segment's own, or on the tick its end cuts, the one the plan
  // precomputed.
  constexpr core::Reference<float> sample(std::int32_t tick, std::int32_t& seg) const {
    if (tick >= plan_.ticked[seg].end_tick) ++seg;  // each holds a tick: one step at most
    return sample_at(tick, plan_.ticked[seg]);
  }

  // The plan at tick inside segment s.
  static constexpr core::Reference<float> sample_at(std::int32_t tick, const Segment& s) {
    core::Reference<float> r = segment_at(s, tick);
    if (tick + 1 >= s.end_tick) r.jerk_mps3 = s.last_jerk_mps3;
    return r;
  }

  constexpr void set_pace_constants(float rate) {
    pc_ = {};
    if (plan_.cruise_piece < 0) return;
    const Segment& c = plan_.seg[plan_.cruise_piece];
    const float vc = c.v_mps, tc = plan_.piece_s[plan_.cruise_piece];
    if (vc == 0.0f) return;
    pc_ = {-rate * vc, rate * vc, Pacing::kMinScale * vc, vc,
           c.p_m + vc * (tc - 3.0f * kTickS), c.p_m, 1.0f / vc, tc};
  }

  // Leaves the integer path after this tick, in the cruise at s = 1: the
  // next tick's state is one tick further along at the cruise's speed.
  constexpr void engage() {
    z_.r_m = ref_.position_m + ref_.velocity_mps * kTickS;
    z_.v_mps = ref_.velocity_mps;
    z_.q_mps = 0.0f;
    mode_ = Mode::kCruise;
  }

  // The reference the scaled path gives at the next tick, without moving
  // on (move_to() plans from it).
  constexpr core::Reference<float> scaled_next() const {
    if (mode_ != Mode::kAfter) return {z_.r_m, z_.v_mps, z_.q_mps * kTicksPerS, 0.0f};
    Scaled z = z_;
    return after_state(z);
  }

  // After the cruise at frozen s: the plan at plan time z.dt_s of segment
  // z.seg (advanced to the one holding it; the target at rest past the
  // end), v, a, j scaled by s, s^2, s^3.
  constexpr core::Reference<float> after_state(Scaled& z) const {
    while (z.dt_s >= plan_.piece_s[z.seg]) {
      z.dt_s -= plan_.piece_s[z.seg];
      if (++z.seg >= plan_.count) return {plan_.target_m, 0.0f, 0.0f, 0.0f};
    }
    const core::Reference<float> p = segment_at_time(plan_.seg[z.seg], z.dt_s);
    return {p.position_m, p.velocity_mps * z.s, p.accel_mps2 * z.s2, p.jerk_mps3 * z.s3};
  }

  // One tick of the scaled path.
  constexpr const core::Reference<float>& step_scaled(float measured_m) {
    if (mode_ == Mode::kAfter) {
      ref_ = after_state(z_);
      if (z_.seg >= plan_.count) mode_ = Mode::kRest;
      z_.dt_s += z_.s_ts;
      return ref_;
    }
    // The paced cruise: this tick's state, then q = a Ts for the next tick
    // (s'' constant over this tick: j = (q - q0) / Ts^2). x = v + q0 / 2 is
    // where v ends if the next q is 0, so q in [v_min - x, v_max - x] keeps
    // v (and s = v / v_c) inside its bounds for ever (pacing.h).
    const float r = z_.r_m, v = z_.v_mps, q0 = z_.q_mps, dir = plan_.direction;
    const float x = v + 0.5f * q0;
    float q = 0.0f;
    if (mode_ == Mode::kCruise) {
      if ((pc_.guard_m - r) * dir > 0.0f) {
        const float lag = (r - measured_m) * dir;
        if (lag > Pacing::kSlowAboveM) {
          q = pc_.slow_q;
          if ((x + q - pc_.v_min) * dir < 0.0f) q = pc_.v_min - x;
        } else if (lag < Pacing::kRecoverBelowM) {
          q = pc_.recover_q;
          if ((x + q - pc_.v_max) * dir > 0.0f) q = pc_.v_max - x;
        }
      } else {
        mode_ = Mode::kClosing;
      }
    }
    const float e = q - q0;
    ref_ = {r, v, q0 * kTicksPerS, e * (kTicksPerS * kTicksPerS)};
    z_.r_m = r + (x + e * (1.0f / 6.0f)) * kTickS;
    z_.v_mps = x + 0.5f * q;
    z_.q_mps = q;
    // Closing: at the cruise's end (plan time (r - start) / v_c) the rest
    // runs at the frozen s from the next segment on.
    if (mode_ == Mode::kClosing) {
      const float tau = (z_.r_m - pc_.start_m) * pc_.inv_cruise_mps;
      if (tau >= pc_.cruise_s) {
        const float sc = z_.v_mps * pc_.inv_cruise_mps;
        z_.seg = plan_.cruise_piece + 1;
        z_.dt_s = tau - pc_.cruise_s;
        z_.s = sc;
        z_.s2 = sc * sc;
        z_.s3 = z_.s2 * sc;
        z_.s_ts = sc * kTickS;
        mode_ = Mode::kAfter;
      }
    }
    return ref_;
  }

  Plan plan_{};  // first: the tick's loads from it use short offsets
  Limits limits_;
  core::Reference<float> ref_{};
  std::int32_t tick_ = 0;
  std::int32_t seg_ = 0;
  Scaled z_{};
  PaceConstants pc_{};
  Mode mode_ = Mode::kRest;
};

}  // namespace aquaservo::motion
