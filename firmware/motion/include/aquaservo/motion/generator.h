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
//
// The tick's scalar T (issue 20): GeneratorT<float> (Generator) evaluates
// the plan's own float segments; any other T (double, loop::StepFixed)
// evaluates T copies of them made when the move is planned (main context),
// with the same operations in the same order, so the tick does no float
// operation. Planning itself stays float (plan.h), main context.
#pragma once

#include <cstdint>
#include <type_traits>

#include "aquaservo/core/feedforward.h"
#include "aquaservo/core/model.h"
#include "aquaservo/motion/pacing.h"
#include "aquaservo/motion/plan.h"
#include "aquaservo/motion/tick_plan.h"

namespace aquaservo::motion {

/// S-curve generator with time scaling over the tick's scalar T. Fixed
/// size, no heap. Not interrupt-safe to share: move_to()/hold() must not
/// preempt step() (the loop masks the tick).
template <class T = float>
class GeneratorT {
  static constexpr bool kFloat = std::is_same_v<T, float>;
  static constexpr T of(float x) { return tick_constant<T>(x); }

 public:
  /// At rest at position_m, limits l (validated by the caller).
  constexpr explicit GeneratorT(float position_m = 0.0f, Limits l = default_limits())
      : limits_(l) {
    hold(position_m);
  }

  /// Stops where it is told: rest at position_m, no plan (a plain setpoint).
  /// O(1) and without a block copy (the loop may call it from the tick);
  /// the old plan stays in place unused.
  constexpr void hold(float position_m) { hold_t(of(position_m), position_m); }

  /// hold() from a T position (for T = float, the same); position_m is
  /// the same value in float, for the plan's reports.
  constexpr void hold_t(T position, float position_m) {
    ref_ = {position, T(0), T(0), T(0)};
    plan_.target_m = position_m;
    if constexpr (!kFloat) tp_.target_m = position;
    mode_ = Mode::kRest;
  }

  /// New target with new limits. The plan starts from the state the
  /// running plan gives the next tick (the state the feedforward already
  /// drives the plant to, scaled or not), or from rest; the next step()
  /// returns that state with the new plan's jerk, at time scale 1.
  /// target_m and l validated by the caller. Main context (~40 plan
  /// evaluations), never from the tick.
  constexpr void move_to(float target_m, const Limits& l) {
    core::Reference<T> next = ref_;
    if (mode_ == Mode::kPlan) {
      std::int32_t seg = seg_;
      next = sample(tick_ + 1, seg);
    } else if (mode_ != Mode::kRest) {
      next = scaled_next();
    }
    limits_ = l;
    plan_ = plan_move(to_float(next.position_m), to_float(next.velocity_mps), to_float(next.accel_mps2), target_m, l);
    if constexpr (!kFloat) tp_ = tick_plan<T>(plan_);
    set_pace_constants(scale_rate_per_tick(l));
    tick_ = -1;
    seg_ = 0;
    mode_ = Mode::kPlan;
  }

  /// Next tick's reference, unpaced (the plan at its own time): position,
  /// velocity and acceleration at the tick, and the mean jerk over the
  /// tick. Interrupt context (the loop's tick).
  constexpr const core::Reference<T>& step() { return step_impl<false>(T(0)); }

  /// Next tick's reference, paced by measured_m, the position the axis
  /// reads at this tick (metres, validated by the caller): inside the
  /// cruise, a lag (r - y along the motion) above Pacing::kSlowAboveM
  /// slows the plan's time from this tick on, below kRecoverBelowM it
  /// recovers towards 1 (pacing.h). O(1) on the integer path (at most one
  /// segment step: Plan::ticked); the scaled path's deceleration walks
  /// the segments by float time, one step per segment. No libm, no
  /// division. Interrupt context (the loop's tick).
  constexpr const core::Reference<T>& step(T measured_m) { return step_impl<true>(measured_m); }

  /// Last emitted reference.
  constexpr const core::Reference<T>& reference() const { return ref_; }
  /// True while a plan runs (the reference is not yet at rest on target).
  constexpr bool moving() const { return mode_ != Mode::kRest; }
  /// True while the running move's time has been slowed (pacing).
  constexpr bool scaled() const { return mode_ > Mode::kPlan; }
  /// Time scale s of the next tick (1 unless scaled()).
  constexpr T time_scale() const {
    if (mode_ == Mode::kAfter) return z_.s;
    return mode_ > Mode::kPlan ? z_.v_mps * pc_.inv_cruise_mps : T(1);
  }
  /// The current plan (for tests and reports).
  constexpr const Plan& plan() const { return plan_; }
  /// Limits of the current plan.
  constexpr const Limits& limits() const { return limits_; }

  /// Control period in T (for float: the float nearest 1 ms), seconds.
  static constexpr T kTickS = tick_constant<T>(static_cast<float>(core::kControlPeriodS));

 private:
  static constexpr T kTicksPerS = tick_constant<T>(static_cast<float>(1.0 / core::kControlPeriodS));
  static constexpr T kHalf = tick_constant<T>(0.5f);

  // The tick's view of the plan: the Plan itself for float, its T copy
  // otherwise (copy_plan()).
  constexpr const auto& ticked(std::int32_t i) const {
    if constexpr (kFloat) return plan_.ticked[i]; else return tp_.ticked[i];
  }
  constexpr const auto& segment(std::int32_t i) const {
    if constexpr (kFloat) return plan_.seg[i]; else return tp_.seg[i];
  }
  constexpr T piece(std::int32_t i) const {
    if constexpr (kFloat) return plan_.piece_s[i]; else return tp_.piece_s[i];
  }
  constexpr T target() const {
    if constexpr (kFloat) return plan_.target_m; else return tp_.target_m;
  }
  constexpr T direction() const {
    if constexpr (kFloat) return plan_.direction; else return tp_.direction;
  }
  static constexpr float to_float(T x) { return core::scalar_to_float(x); }


  // The tick: kPaced, measured_m paces the cruise; otherwise it never
  // does (the float generator's NaN measurement, which compares false).
  template <bool kPaced>
  constexpr const core::Reference<T>& step_impl(T measured_m) {
    if (mode_ != Mode::kPlan) return mode_ != Mode::kRest ? step_scaled<kPaced>(measured_m) : ref_;
    ++tick_;
    if (tick_ >= ticked(seg_).end_tick) {  // each segment holds a tick: one step at most
      if (++seg_ >= plan_.ticked_count) {  // the rest segment: the target exactly, at rest
        ref_ = {target(), T(0), T(0), T(0)};
        mode_ = Mode::kRest;
        return ref_;
      }
    }
    const auto& s = ticked(seg_);
    if (seg_ != plan_.cruise) {
      ref_ = sample_at(tick_, s);
      return ref_;
    }
    // The cruise (a = 0 and jerk +-0 exactly): segment_at()'s polynomial
    // reduces to p + v dt, v, +0 bit for bit, so it is evaluated as that.
    // Lagging with at least two ticks left in it: slow from the next tick
    // on (this tick's reference is the plan's own).
    const T dt = T(static_cast<int>(tick_ - s.start_tick)) * kTickS + s.offset_s;
    ref_ = {s.p_m + s.v_mps * dt, s.v_mps, T(0), tick_ + 1 >= s.end_tick ? s.last_jerk_mps3 : s.jerk_mps3};
    if constexpr (kPaced) {
      if ((ref_.position_m - measured_m) * direction() > of(Pacing::kSlowAboveM) && tick_ + 2 < s.end_tick)
        engage();
    }
    return ref_;
  }

  // State of the scaled path for the next tick. In the cruise: the
  // reference's position and velocity and q = a Ts (the cruise is linear
  // in plan time, so the scaled reference is this state itself). After
  // it: the segment, the plan time since its start and the frozen scale.
  struct Scaled {
    T r_m, v_mps, q_mps;
    std::int32_t seg;
    T dt_s, s, s2, s3, s_ts;
  };

  // Per-move constants of the paced cruise (move_to(), main context).
  struct PaceConstants {
    T slow_q, recover_q;  // q = a Ts when slowing / recovering: -/+ D v_c
    T v_min, v_max;     // kMinScale v_c and v_c
    T guard_m;          // past this (along plan_.direction), s' goes to 0: 3 Ts of plan time before the cruise's end
    T start_m;          // cruise start position
    T inv_cruise_mps;   // 1 / v_c
    T cruise_s;         // cruise duration, plan time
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
  constexpr core::Reference<T> sample(std::int32_t tick, std::int32_t& seg) const {
    if (tick >= ticked(seg).end_tick) ++seg;  // each holds a tick: one step at most
    return sample_at(tick, ticked(seg));
  }

  // The plan at tick inside segment s.
  template <class S>
  static constexpr core::Reference<T> sample_at(std::int32_t tick, const S& s) {
    core::Reference<T> r = segment_at_tick<T>(s, tick);
    if (tick + 1 >= s.end_tick) r.jerk_mps3 = s.last_jerk_mps3;
    return r;
  }

  // Computed in float (main context: 1 / v_c is a division), then in T.
  constexpr void set_pace_constants(float rate) {
    pc_ = {};
    if (plan_.cruise_piece < 0) return;
    const Segment& c = plan_.seg[plan_.cruise_piece];
    const float vc = c.v_mps, tc = plan_.piece_s[plan_.cruise_piece];
    if (vc == 0.0f) return;
    const float ts = static_cast<float>(core::kControlPeriodS);
    pc_ = {of(-rate * vc), of(rate * vc), of(Pacing::kMinScale * vc), of(vc),
           of(c.p_m + vc * (tc - 3.0f * ts)), of(c.p_m), of(1.0f / vc), of(tc)};
  }

  // Leaves the integer path after this tick, in the cruise at s = 1: the
  // next tick's state is one tick further along at the cruise's speed.
  constexpr void engage() {
    z_.r_m = ref_.position_m + ref_.velocity_mps * kTickS;
    z_.v_mps = ref_.velocity_mps;
    z_.q_mps = T(0);
    mode_ = Mode::kCruise;
  }

  // The reference the scaled path gives at the next tick, without moving
  // on (move_to() plans from it).
  constexpr core::Reference<T> scaled_next() const {
    if (mode_ != Mode::kAfter) return {z_.r_m, z_.v_mps, z_.q_mps * kTicksPerS, T(0)};
    Scaled z = z_;
    return after_state(z);
  }

  // After the cruise at frozen s: the plan at plan time z.dt_s of segment
  // z.seg (advanced to the one holding it; the target at rest past the
  // end), v, a, j scaled by s, s^2, s^3.
  constexpr core::Reference<T> after_state(Scaled& z) const {
    while (z.dt_s >= piece(z.seg)) {
      z.dt_s -= piece(z.seg);
      if (++z.seg >= plan_.count) return {target(), T(0), T(0), T(0)};
    }
    const core::Reference<T> p = segment_at_time<T>(segment(z.seg), z.dt_s);
    return {p.position_m, p.velocity_mps * z.s, p.accel_mps2 * z.s2, p.jerk_mps3 * z.s3};
  }

  // One tick of the scaled path.
  template <bool kPaced>
  constexpr const core::Reference<T>& step_scaled(T measured_m) {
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
    const T r = z_.r_m, v = z_.v_mps, q0 = z_.q_mps, dir = direction();
    const T x = v + kHalf * q0;
    T q = T(0);
    if (mode_ == Mode::kCruise) {
      if ((pc_.guard_m - r) * dir > T(0)) {
        // Unpaced (the float generator's NaN measurement): q stays 0.
        if constexpr (kPaced) {
          const T lag = (r - measured_m) * dir;
          if (lag > of(Pacing::kSlowAboveM)) {
            q = pc_.slow_q;
            if ((x + q - pc_.v_min) * dir < T(0)) q = pc_.v_min - x;
          } else if (lag < of(Pacing::kRecoverBelowM)) {
            q = pc_.recover_q;
            if ((x + q - pc_.v_max) * dir > T(0)) q = pc_.v_max - x;
          }
        }
      } else {
        mode_ = Mode::kClosing;
      }
    }
    const T e = q - q0;
    ref_ = {r, v, q0 * kTicksPerS, e * (kTicksPerS * kTicksPerS)};
    z_.r_m = r + (x + e * tick_constant<T>(1.0f / 6.0f)) * kTickS;
    z_.v_mps = x + kHalf * q;
    z_.q_mps = q;
    // Closing: at the cruise's end (plan time (r - start) / v_c) the rest
    // runs at the frozen s from the next segment on.
    if (mode_ == Mode::kClosing) {
      const T tau = (z_.r_m - pc_.start_m) * pc_.inv_cruise_mps;
      if (tau >= pc_.cruise_s) {
        const T sc = z_.v_mps * pc_.inv_cruise_mps;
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
  core::Reference<T> ref_{};
  std::int32_t tick_ = 0;
  std::int32_t seg_ = 0;
  Scaled z_{};
  PaceConstants pc_{};
  Mode mode_ = Mode::kRest;
  // T != float: the tick's view of plan_ in T (an empty member for float).
  [[no_unique_address]] std::conditional_t<kFloat, NoTickPlan, TickPlan<T>> tp_{};
};

/// The float generator (the M4F image's, the golden hashes').
using Generator = GeneratorT<float>;

}  // namespace aquaservo::motion
