// The link's "move to" request (a profiled move with its limits) and the
// bench of the generator + feedforward step: two message types of their
// own (group 0x30..0x3F; 0x10.. is the device group, 0x20.. the parameter
// group), so the rest of the protocol (messages.h, message_codec.h) is
// unchanged. Pure, constexpr; decoders check the layout only, the loop
// validates the values (ControlLoop::move_to).
#pragma once

#include "aquaservo/motion/limits.h"
#include "aquaservo/protocol/message_codec.h"

namespace aquaservo::protocol {

/// Host -> target: profiled move; reply kStatus (kOk, or kBadValue when
/// the target or a limit is out of range or the running move is faster
/// than the new limits allow).
inline constexpr Type kMoveToType = static_cast<Type>(0x30);
/// Host -> target: time `iterations` generator + feedforward steps; the
/// payload of Bench, reply kBenchReply.
inline constexpr Type kBenchMotionType = static_cast<Type>(0x31);

/// A profiled move to target_m under limits (SI units).
struct MoveTo {
  float target_m;
  motion::Limits limits;
};

/// Bench of the profiled step: the estimator's step plus the generator's
/// step and the feedforward, as the loop runs them during a move.
struct BenchMotion {
  Bench bench;
};

/// Frames a MoveTo message; pure, interrupt-safe.
constexpr Wire encode(const MoveTo& m) {
  return pack(kMoveToType, [&](Writer& w) {
    w.f32(m.target_m);
    w.f32(m.limits.velocity_mps);
    w.f32(m.limits.accel_mps2);
    w.f32(m.limits.jerk_mps3);
  });
}

/// Decodes a MoveTo payload; false for another type or a wrong length.
constexpr bool decode(const Frame& f, MoveTo& out) {
  if (f.type != std::uint8_t(kMoveToType)) return false;
  Reader r(f.payload, f.length);
  out.target_m = r.f32();
  out.limits.velocity_mps = r.f32();
  out.limits.accel_mps2 = r.f32();
  out.limits.jerk_mps3 = r.f32();
  return r.done();
}

/// Frames a BenchMotion message; pure, interrupt-safe.
constexpr Wire encode(const BenchMotion& b) {
  return pack(kBenchMotionType, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(b.bench.estimator));
    w.u32(b.bench.iterations);
  });
}

/// Decodes a BenchMotion payload; false for another type or a wrong length.
constexpr bool decode(const Frame& f, BenchMotion& out) {
  if (f.type != std::uint8_t(kBenchMotionType)) return false;
  Reader r(f.payload, f.length);
  out.bench.estimator = static_cast<core::Estimator>(r.u8());
  out.bench.iterations = r.u32();
  return r.done();
}

}  // namespace aquaservo::protocol
