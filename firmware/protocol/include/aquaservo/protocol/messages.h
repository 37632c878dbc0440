// The messages of link protocol version 1 (frame.h) and their payload
// codecs. Host -> target requests have types below 0x80; each gets exactly
// one reply, of type request | 0x80 or kStatus.
//
// Decoders check only the layout (length); the values are validated by
// whoever uses them (the target with core::validate(), the loop's sample
// checks), because firmware never trusts a value it did not validate.
#pragma once

#include <cstdint>

#include "aquaservo/core/config.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/protocol/codec.h"
#include "aquaservo/protocol/frame.h"

namespace aquaservo::protocol {

/// Message types.
enum class Type : std::uint8_t {
  kHello = 0x01,     ///< host asks who is there; reply kHelloReply
  kConfig = 0x02,    ///< controller configuration; reply kStatus
  kSample = 0x03,    ///< one tick's sensor sample; reply kCommand (or kStatus)
  kSetpoint = 0x04,  ///< new setpoint; reply kStatus
  kBench = 0x05,     ///< time a batch of control steps; reply kBenchReply
  kObserve = 0x06,   ///< read back the valve outputs; reply kObserveReply
  kStatus = 0x80,
  kHelloReply = 0x81,
  kCommand = 0x83,
  kBenchReply = 0x85,
  kObserveReply = 0x86,
};

/// Outcome carried by kStatus.
enum class Status : std::uint8_t {
  kOk = 0,
  kBadConfig = 1,      ///< detail = core::ConfigError
  kBadFrame = 2,       ///< payload length wrong for its type
  kUnknownType = 3,
  kNotConfigured = 4,  ///< sample before a successful configuration
  kBusy = 5,           ///< board is running its own tick; reset to reconfigure
  kBadValue = 6,       ///< setpoint outside the stroke, bench count out of range
};

/// Board identities reported in kHelloReply.
enum class BoardId : std::uint8_t { kQemuMps2An386 = 1, kStm32f407 = 2 };

/// Host -> target: who is there? Empty payload.
struct Hello {};

/// The board's identity and converter scalings.
struct HelloReply {
  std::uint8_t protocol_version;
  BoardId board;
  std::uint32_t timestamp_hz;  ///< unit of compute times and bench counts
  hal::AdcScale adc;           ///< how the board reads position codes
  hal::DacScale dac;           ///< how the board writes valve codes
};

/// Outcome of a request that has no data reply, or a refusal.
struct StatusReply {
  Type request;
  Status status;
  std::uint8_t detail;  ///< ConfigError for kBadConfig, loop Fault for samples
};

/// One tick's raw sensor sample (processor in the loop).
struct Sample {
  std::uint32_t seq;  ///< tick number, echoed in the reply
  hal::SensorSample sensors;
};

/// What the tick computed from a Sample.
struct CommandReply {
  std::uint32_t seq;
  std::int32_t valve_code;
  float estimate[3];        ///< the estimate that produced the command
  std::uint8_t fault;       ///< loop::Fault, 0 while running
  std::uint32_t compute;    ///< tick compute time, timestamp units
};

/// New position setpoint, metres (checked against the stroke).
struct Setpoint {
  float setpoint_m;
};

/// Time `iterations` control steps of one estimator on the target.
struct Bench {
  core::Estimator estimator;
  std::uint32_t iterations;
};

/// Largest accepted kBench batch: keeps one request far below any link timeout.
inline constexpr std::uint32_t kMaxBenchIterations = 100000;

/// Result of a Bench request.
struct BenchReply {
  core::Estimator estimator;
  std::uint32_t iterations;
  std::uint32_t elapsed;   ///< timestamp units for `iterations` steps
  std::uint32_t baseline;  ///< the same loop around an empty step
  std::uint32_t timestamp_hz;
};

/// Host -> target: read back the valve outputs. Empty payload.
struct Observe {};

/// The valve outputs as the board itself holds them (on a real board, read
/// back from the DAC and GPIO registers): what the backend contract checks.
struct ObserveReply {
  std::int32_t valve_code;          ///< DAC code being output
  bool valve_enabled;               ///< state of the valve-enable line
  std::uint32_t watchdog_refreshes; ///< refresh_watchdog() calls since reset
};

// ---- encoders: payload -> Wire (pure) ----

/// Frames the payload that fill(Writer&) writes; pure.
template <class Fill>
constexpr Wire pack(Type t, Fill fill) {
  std::uint8_t p[kMaxPayload]{};
  Writer w(p, sizeof p);
  fill(w);
  return encode_frame(static_cast<std::uint8_t>(t), p, w.size());
}

/// Encodes a message; one overload per message, each pure.
constexpr Wire encode(const Hello&) { return encode_frame(std::uint8_t(Type::kHello), nullptr, 0); }

constexpr Wire encode(const core::ControllerConfig& c) {
  return pack(Type::kConfig, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(c.estimator));
    w.u8(static_cast<std::uint8_t>(c.design));
    w.u8(c.observer_x0_given ? 1 : 0);
    w.f32(c.kp_v_per_m);
    w.f32(c.pf_rad_s);
    w.f32(c.setpoint_m);
    w.f32(c.observer_x0_m);
  });
}

constexpr Wire encode(const Sample& s) {
  return pack(Type::kSample, [&](Writer& w) {
    w.u32(s.seq);
    w.i32(s.sensors.position_code);
    w.f32(s.sensors.velocity_mps);
    w.f32(s.sensors.accel_mps2);
    w.u8(s.sensors.rates_valid ? 1 : 0);
  });
}

constexpr Wire encode(const Setpoint& s) {
  return pack(Type::kSetpoint, [&](Writer& w) {
    w.f32(s.setpoint_m);
  });
}

constexpr Wire encode(const Bench& b) {
  return pack(Type::kBench, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(b.estimator));
    w.u32(b.iterations);
  });
}

constexpr Wire encode(const Observe&) {
  return encode_frame(std::uint8_t(Type::kObserve), nullptr, 0);
}

constexpr Wire encode(const ObserveReply& o) {
  return pack(Type::kObserveReply, [&](Writer& w) {
    w.i32(o.valve_code);
    w.u8(o.valve_enabled ? 1 : 0);
    w.u32(o.watchdog_refreshes);
  });
}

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
  });
}

constexpr Wire encode(const StatusReply& s) {
  return pack(Type::kStatus, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(s.request));
    w.u8(static_cast<std::uint8_t>(s.status));
    w.u8(s.detail);
  });
}

constexpr Wire encode(const CommandReply& c) {
  return pack(Type::kCommand, [&](Writer& w) {
    w.u32(c.seq);
    w.i32(c.valve_code);
    for (float e : c.estimate) w.f32(e);
    w.u8(c.fault);
    w.u32(c.compute);
  });
}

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
  out.observer_x0_given = given != 0;
  return r.done() && given <= 1;
}

constexpr bool decode(const Frame& f, Sample& out) {
  if (f.type != std::uint8_t(Type::kSample)) return false;
  Reader r(f.payload, f.length);
  out.seq = r.u32();
  out.sensors.position_code = r.i32();
  out.sensors.velocity_mps = r.f32();
  out.sensors.accel_mps2 = r.f32();
  const std::uint8_t valid = r.u8();
  out.sensors.rates_valid = valid != 0;
  return r.done() && valid <= 1;
}

constexpr bool decode(const Frame& f, Setpoint& out) {
  if (f.type != std::uint8_t(Type::kSetpoint)) return false;
  Reader r(f.payload, f.length);
  out.setpoint_m = r.f32();
  return r.done();
}

constexpr bool decode(const Frame& f, Bench& out) {
  if (f.type != std::uint8_t(Type::kBench)) return false;
  Reader r(f.payload, f.length);
  out.estimator = static_cast<core::Estimator>(r.u8());
  out.iterations = r.u32();
  return r.done();
}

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
  return r.done();
}

constexpr bool decode(const Frame& f, StatusReply& out) {
  if (f.type != std::uint8_t(Type::kStatus)) return false;
  Reader r(f.payload, f.length);
  out.request = static_cast<Type>(r.u8());
  out.status = static_cast<Status>(r.u8());
  out.detail = r.u8();
  return r.done();
}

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
