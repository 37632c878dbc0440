// The plan as the tick reads it, in the tick's scalar T (issue 20).
//
// The generator plans in float (plan.h, main context). A generator over
// another T (double, loop::StepFixed) evaluates T copies of the plan's
// segments, made once per move, with the operations segment_at_time()
// uses in the same order: its tick then does no float operation. For
// float these helpers are plan.h's functions themselves, bit for bit.
#pragma once

#include <cstdint>
#include <type_traits>

#include "aquaservo/core/scalar.h"
#include "aquaservo/motion/plan.h"

namespace aquaservo::motion {

/// A float constant of the tick in T: for float the constant itself
/// (for Fixed: exact, integer operations: hold() may run in the tick).
template <class T>
constexpr T tick_constant(float x) {
  return core::scalar_from_float<T>(x);
}

/// A plan segment in the tick's scalar T (Segment's fields, same names).
template <class T>
struct TickSegment {
  std::int32_t start_tick;  ///< as Segment::start_tick
  std::int32_t end_tick;    ///< as Segment::end_tick
  T offset_s;               ///< as Segment::offset_s
  T p_m;                    ///< as Segment::p_m
  T v_mps;                  ///< as Segment::v_mps
  T a_mps2;                 ///< as Segment::a_mps2
  T jerk_mps3;              ///< as Segment::jerk_mps3
  T last_jerk_mps3;         ///< as Segment::last_jerk_mps3
};

/// The parts of a Plan the tick reads, in T (GeneratorT<T>, T != float).
template <class T>
struct TickPlan {
  TickSegment<T> ticked[Plan::kMaxSegments + 1];  ///< Plan::ticked in T
  TickSegment<T> seg[Plan::kMaxSegments];         ///< Plan::seg in T
  T piece_s[Plan::kMaxSegments];                  ///< Plan::piece_s in T
  T target_m;                                     ///< Plan::target_m in T
  T direction;                                    ///< Plan::direction in T
};

/// Nothing: the float generator reads its Plan directly.
struct NoTickPlan {};

/// The plan's tick view in T (main context, when the move is planned).
template <class T>
constexpr TickPlan<T> tick_plan(const Plan& p) {
  const auto seg = [](const Segment& s) {
    const auto t = [](float x) { return tick_constant<T>(x); };
    return TickSegment<T>{s.start_tick, s.end_tick, t(s.offset_s), t(s.p_m), t(s.v_mps), t(s.a_mps2), t(s.jerk_mps3),
                          t(s.last_jerk_mps3)};
  };
  TickPlan<T> out{};
  for (int i = 0; i < Plan::kMaxSegments + 1; ++i) out.ticked[i] = seg(p.ticked[i]);
  for (int i = 0; i < Plan::kMaxSegments; ++i) {
    out.seg[i] = seg(p.seg[i]);
    out.piece_s[i] = tick_constant<T>(p.piece_s[i]);
  }
  out.target_m = tick_constant<T>(p.target_m);
  out.direction = tick_constant<T>(p.direction);
  return out;
}

/// segment_at_time() in T: the same operations in the same order (for
/// float, segment_at_time() itself). S is Segment or TickSegment<T>.
template <class T, class S>
constexpr core::Reference<T> segment_at_time(const S& s, T dt_s) {
  if constexpr (std::is_same_v<T, float>) {
    return segment_at_time(s, dt_s);
  } else {
    const T j = s.jerk_mps3, dt = dt_s, half = tick_constant<T>(0.5f);
    return {s.p_m + (s.v_mps + (s.a_mps2 * half + j * dt * tick_constant<T>(1.0f / 6.0f)) * dt) * dt,
            s.v_mps + (s.a_mps2 + j * dt * half) * dt, s.a_mps2 + j * dt, j};
  }
}

/// segment_at() in T: at tick since the plan's origin.
template <class T, class S>
constexpr core::Reference<T> segment_at_tick(const S& s, std::int32_t tick) {
  if constexpr (std::is_same_v<T, float>) {
    return segment_at(s, tick);
  } else {
    return segment_at_time<T>(s, T(static_cast<int>(tick - s.start_tick)) * tick_constant<T>(static_cast<float>(core::kControlPeriodS)) + s.offset_s);
  }
}

}  // namespace aquaservo::motion
