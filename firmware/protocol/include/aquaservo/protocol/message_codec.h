// Encoders and decoders of the protocol's messages (messages.h): pure,
// constexpr, one overload per message. Decoders check the layout only;
// values are validated by whoever uses them.
#pragma once

#include <cstdint>

#include "aquaservo/protocol/codec.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/messages.h"

namespace aquaservo::protocol {

// ---- encoders: payload -> Wire (pure) ----

/// Frames the payload that fill(Writer&) writes; pure.
template <class Fill>
constexpr Wire pack(Type t, Fill fill) {
  std::uint8_t p[kMaxPayload]{};
  Writer w(p, sizeof p);
  fill(w);
  return encode_frame(static_cast<std::uint8_t>(t), p, w.size());
}

/// Frames a request without payload, of any group (the device group's
/// kLinkMode, kHeartbeat, kFaultClear; the telemetry group's kTraceTrigger,
/// kTraceInfo, kTimingSnapshot; the identification group's kAbort, kGet);
/// pure.
constexpr Wire encode_empty(Type t) { return encode_frame(static_cast<std::uint8_t>(t), nullptr, 0); }

/// Encodes a message; one overload per message, each pure.
constexpr Wire encode(const Hello&) { return encode_frame(std::uint8_t(Type::kHello), nullptr, 0); }

/// Frames a configuration message; pure, interrupt-safe.
constexpr Wire encode(const core::ControllerConfig& c) {
  return pack(Type::kConfig, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(c.estimator));
    w.u8(static_cast<std::uint8_t>(c.design));
    w.u8(c.observer_x0_given ? 1 : 0);
    w.f32(c.kp_v_per_m);
    w.f32(c.pf_rad_s);
    w.f32(c.setpoint_m);
    w.f32(c.observer_x0_m);
    w.u8(static_cast<std::uint8_t>(c.observer_gain));
    w.f32(c.design_noise_std_m);
    w.f32(c.design_resolution_m);
    w.f32(c.disturbance_v_rt_hz);
  });
}

/// Writes one tick's sensor block (position code, rates, rates flag): the
/// layout a Sample and a supervised Tick share. Pure, interrupt-safe.
constexpr void put_sensors(Writer& w, const hal::SensorSample& s) {
  w.i32(s.position_code);
  w.f32(s.velocity_mps);
  w.f32(s.accel_mps2);
  w.u8(s.rates_valid ? 1 : 0);
}

/// Reads the block put_sensors() writes; false when the rates flag is not
/// 0/1 (the caller still checks the frame's length). Pure, interrupt-safe.
constexpr bool get_sensors(Reader& r, hal::SensorSample& s) {
  s.position_code = r.i32();
  s.velocity_mps = r.f32();
  s.accel_mps2 = r.f32();
  const std::uint8_t valid = r.u8();
  s.rates_valid = valid != 0;
  return valid <= 1;
}

/// Frames a Sample message; pure, interrupt-safe.
constexpr Wire encode(const Sample& s) {
  return pack(Type::kSample, [&](Writer& w) {
    w.u32(s.seq);
    put_sensors(w, s.sensors);
  });
}

/// Frames a Setpoint message; pure, interrupt-safe.
constexpr Wire encode(const Setpoint& s) {
  return pack(Type::kSetpoint, [&](Writer& w) {
    w.f32(s.setpoint_m);
  });
}

/// Frames a Bench message; pure, interrupt-safe.
constexpr Wire encode(const Bench& b) {
  return pack(Type::kBench, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(b.estimator));
    w.u32(b.iterations);
  });
}

/// Frames an Observe message; pure, interrupt-safe.
constexpr Wire encode(const Observe&) {
  return encode_frame(std::uint8_t(Type::kObserve), nullptr, 0);
}

/// Frames an ObserveReply message; pure, interrupt-safe.
constexpr Wire encode(const ObserveReply& o) {
  return pack(Type::kObserveReply, [&](Writer& w) {
    w.i32(o.valve_code);
    w.u8(o.valve_enabled ? 1 : 0);
    w.u32(o.watchdog_refreshes);
  });
}

/// Frames a HelloReply message; pure, interrupt-safe.
constexpr Wire encode(const HelloReply& h) {
  return pack(Type::kHelloReply, [&](Writer& w) {
    w.u8(h.protocol_version);
    w.u8(static_cast<std::uint8_t>(h.board));
    w.u32(h.timestamp_hz);
    w.f32(h.adc.metres_per_count);
    w.f32(h.adc.offset_m);
    w.i32(h.adc.min_code);
    w.i32(h.adc.max_code);
    w.f32(h.dac.counts_per_volt);
    w.i32(h.dac.zero_code);
    w.i32(h.dac.min_code);
    w.i32(h.dac.max_code);
    w.u32(h.last_sequence);
    w.u32(h.stale_frames);
  });
}

/// Frames a StatusReply message; pure, interrupt-safe.
constexpr Wire encode(const StatusReply& s) {
  return pack(Type::kStatus, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(s.request));
    w.u8(static_cast<std::uint8_t>(s.status));
    w.u8(s.detail);
  });
}

/// Frames a CommandReply message; pure, interrupt-safe.
constexpr Wire encode(const CommandReply& c) {
  return pack(Type::kCommand, [&](Writer& w) {
    w.u32(c.seq);
    w.i32(c.valve_code);
    for (float e : c.estimate) w.f32(e);
    w.u8(c.fault);
    w.u32(c.compute);
  });
}

/// Frames a BenchReply message; pure, interrupt-safe.
constexpr Wire encode(const BenchReply& b) {
  return pack(Type::kBenchReply, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(b.estimator));
    w.u32(b.iterations);
    w.u32(b.elapsed);
    w.u32(b.baseline);
    w.u32(b.timestamp_hz);
  });
}

// ---- decoders: Frame -> message; false when type or length is wrong ----

/// Decodes f into out; false when f is not this message or its length is wrong.
constexpr bool decode(const Frame& f, core::ControllerConfig& out) {
  if (f.type != std::uint8_t(Type::kConfig)) return false;
  Reader r(f.payload, f.length);
  out.estimator = static_cast<core::Estimator>(r.u8());
  out.design = static_cast<core::Design>(r.u8());
  const std::uint8_t given = r.u8();
  out.kp_v_per_m = r.f32();
  out.pf_rad_s = r.f32();
  out.setpoint_m = r.f32();
  out.observer_x0_m = r.f32();
  out.observer_gain = static_cast<core::ObserverGain>(r.u8());
  out.design_noise_std_m = r.f32();
  out.design_resolution_m = r.f32();
  out.disturbance_v_rt_hz = r.f32();
  out.observer_x0_given = given != 0;
  return r.done() && given <= 1;
}

/// Decodes a Sample payload; false for another type or a wrong length.
constexpr bool decode(const Frame& f, Sample& out) {
  if (f.type != std::uint8_t(Type::kSample)) return false;
  Reader r(f.payload, f.length);
  out.seq = r.u32();
  const bool sensors_ok = get_sensors(r, out.sensors);
  return r.done() && sensors_ok;
}

/// Decodes a Setpoint payload; false for another type or a wrong length.
constexpr bool decode(const Frame& f, Setpoint& out) {
  if (f.type != std::uint8_t(Type::kSetpoint)) return false;
  Reader r(f.payload, f.length);
  out.setpoint_m = r.f32();
  return r.done();
}

/// Decodes a Bench payload; false for another type or a wrong length.
constexpr bool decode(const Frame& f, Bench& out) {
  if (f.type != std::uint8_t(Type::kBench)) return false;
  Reader r(f.payload, f.length);
  out.estimator = static_cast<core::Estimator>(r.u8());
  out.iterations = r.u32();
  return r.done();
}

/// Payload bytes of a HelloReply; the version-1 layout has 8 fewer (no
/// last_sequence, stale_frames).
inline constexpr std::uint8_t kHelloReplyBytes = 46;

/// Decodes a HelloReply payload (either layout); false for another type or
/// a wrong length.
constexpr bool decode(const Frame& f, HelloReply& out) {
  if (f.type != std::uint8_t(Type::kHelloReply)) return false;
  Reader r(f.payload, f.length);
  out.protocol_version = r.u8();
  out.board = static_cast<BoardId>(r.u8());
  out.timestamp_hz = r.u32();
  out.adc.metres_per_count = r.f32();
  out.adc.offset_m = r.f32();
  out.adc.min_code = r.i32();
  out.adc.max_code = r.i32();
  out.dac.counts_per_volt = r.f32();
  out.dac.zero_code = r.i32();
  out.dac.min_code = r.i32();
  out.dac.max_code = r.i32();
  // The version-1 layout (a legacy reply) ends before the sequence fields.
  const bool numbered = f.length == kHelloReplyBytes;
  out.last_sequence = numbered ? r.u32() : 0;
  out.stale_frames = numbered ? r.u32() : 0;
  return r.done();
}

/// Decodes a StatusReply payload; false for another type or a wrong length.
constexpr bool decode(const Frame& f, StatusReply& out) {
  if (f.type != std::uint8_t(Type::kStatus)) return false;
  Reader r(f.payload, f.length);
  out.request = static_cast<Type>(r.u8());
  out.status = static_cast<Status>(r.u8());
  out.detail = r.u8();
  return r.done();
}

/// Decodes a CommandReply payload; false for another type or a wrong length.
constexpr bool decode(const Frame& f, CommandReply& out) {
  if (f.type != std::uint8_t(Type::kCommand)) return false;
  Reader r(f.payload, f.length);
  out.seq = r.u32();
  out.valve_code = r.i32();
  for (float& e : out.estimate) e = r.f32();
  out.fault = r.u8();
  out.compute = r.u32();
  return r.done();
}

/// Decodes a BenchReply payload; false for another type or a wrong length.
constexpr bool decode(const Frame& f, BenchReply& out) {
  if (f.type != std::uint8_t(Type::kBenchReply)) return false;
  Reader r(f.payload, f.length);
  out.estimator = static_cast<core::Estimator>(r.u8());
  out.iterations = r.u32();
  out.elapsed = r.u32();
  out.baseline = r.u32();
  out.timestamp_hz = r.u32();
  return r.done();
}

/// Decodes a ObserveReply payload; false for another type or a wrong length.
constexpr bool decode(const Frame& f, ObserveReply& out) {
  if (f.type != std::uint8_t(Type::kObserveReply)) return false;
  Reader r(f.payload, f.length);
  out.valve_code = r.i32();
  const std::uint8_t enabled = r.u8();
  out.valve_enabled = enabled != 0;
  out.watchdog_refreshes = r.u32();
  return r.done() && enabled <= 1;
}

}  // namespace aquaservo::protocol
