// Link messages of the technician functions (firmware/technician, run on
// the board by app::TechnicianService). Group 0x70..0x7F (replies | 0x80);
// 0x10.. is the device group, 0x20.. parameters, 0x30.. motion, 0x40..
// identification, 0x50.. telemetry, 0x60.. plant side and settings.
//
//   kValveTestStart 0x70 {f32 voltage, u32 duration_ticks, u32 settle_ticks,
//                         f32 travel_limit}                      -> kStatus
//   kValveTestAbort 0x71 {}                                      -> kStatus
//   kValveTestGet   0x72 {}                                      -> kValveTestReply
//   kValveTestReply 0xF2 {u8 phase, u32 ticks, f32 voltage, f32 travel, f32 velocity,
//                         f32 gain, u8 gain_valid, f32 valve_sign, u8 fault}
//   kFaultDetail    0x74 {u8 index}                              -> kFaultDetailReply
//   kFaultDetailReply 0xF4 {u8 index, u8 size, u8 code, u32 tick, f32 value,
//                         u8 position_known, f32 position, u8 monitor_enabled,
//                         f32 threshold, u8 reaction}
//   kNullOffsetStart 0x76 {u32 ticks}                            -> kStatus
//   kNullOffsetGet   0x77 {}                                     -> kNullOffsetReply
//   kNullOffsetReply 0xF7 {u8 phase, u32 ticks, u32 length, f32 mean, f32 drift,
//                         u8 at_rest, f32 offset_now}
//   kJog            0x78 {f32 velocity}                          -> kStatus
//
// Pure, constexpr; decoders check the layout only, the board validates the
// values (technician::check_start) and refuses with the reason.
#pragma once

#include <cstdint>

#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/technician/jog.h"
#include "aquaservo/technician/null_offset.h"
#include "aquaservo/technician/valve_test.h"

namespace aquaservo::protocol {

/// Message types of the technician group.
namespace technician_msg {
inline constexpr Type kValveTestStart{0x70};  ///< arm the valve test (DISABLED only); reply kStatus
inline constexpr Type kValveTestAbort{0x71};  ///< stop it (valve to 0 V, DISABLED); reply kStatus
inline constexpr Type kValveTestGet{0x72};    ///< how it stands and what it measured; reply kValveTestReply
inline constexpr Type kFaultDetail{0x74};     ///< one fault entry with its context; reply kFaultDetailReply
inline constexpr Type kNullOffsetStart{0x76};  ///< measure the null offset (ACTIVE, at rest); reply kStatus
inline constexpr Type kNullOffsetGet{0x77};    ///< how it stands and what it found; reply kNullOffsetReply
inline constexpr Type kJog{0x78};  ///< jog at a velocity (0: release); the master repeats it; reply kStatus
inline constexpr Type kValveTestReply{0xF2};
inline constexpr Type kNullOffsetReply{0xF7};
inline constexpr Type kFaultDetailReply{0xF4};
}  // namespace technician_msg

/// Where the board's valve test stands (kValveTestReply phase byte); the
/// same course as the identification experiment's (ident_codec.h).
enum class ValveTestPhase : std::uint8_t {
  kIdle = 0,     ///< none armed since reset
  kArmed = 1,    ///< accepted; runs from the first tick the master requests ACTIVE
  kRunning = 2,  ///< driving the valve
  kDone = 3,     ///< duration elapsed; DISABLED
  kTravel = 4,   ///< the travel limit stopped it; DISABLED
  kAborted = 5,  ///< abort request, or the master lowered its request; DISABLED
  kFault = 6,    ///< a monitor tripped: the supervisor's reaction (fault in `fault`)
};

/// kValveTestStart payload.
struct ValveTestStart {
  technician::ValveTestConfig config;
};

/// kValveTestReply: the test's course and what it measured.
struct ValveTestReply {
  ValveTestPhase phase;
  technician::ValveTestResult result;
  float voltage_v;      ///< the command of the armed (or last) test
  float valve_sign;     ///< the active parameter set's valve.sign (+1 / -1)
  std::uint8_t fault;   ///< supervisor::FaultCode that stopped it (kFault), else 0
};

/// kFaultDetail payload: entry index, 0 = newest.
struct FaultDetailRead {
  std::uint8_t index;
};

/// kFaultDetailReply: a fault history entry with where the axis was and
/// what its monitor is set to now.
struct FaultDetail {
  std::uint8_t index;           ///< as asked
  std::uint8_t size;            ///< entries held (index >= size: an empty record)
  std::uint8_t code;            ///< supervisor::FaultCode or a boot code
  std::uint32_t tick;           ///< supervised tick of the fault (ms since boot at 1 kHz)
  float value;                  ///< the monitored value that tripped it
  bool position_known;          ///< the board recorded the position at that tick
  float position_m;             ///< measured position at the fault, metres
  bool monitor_enabled;         ///< the governing monitor's configuration now
  float threshold;              ///< its threshold, the monitor's unit
  std::uint8_t reaction;        ///< supervisor::Reaction
};

/// Where the null-offset measurement stands (kNullOffsetReply phase byte).
enum class NullOffsetPhase : std::uint8_t {
  kIdle = 0,     ///< none since reset
  kRunning = 1,  ///< measuring
  kDone = 2,     ///< measured (at_rest says whether it is usable)
  kAborted = 3,  ///< the axis left ACTIVE (or a move started) before the end
};

/// kNullOffsetStart payload.
struct NullOffsetStart {
  std::uint32_t ticks;  ///< measurement length, NullOffsetRanges
};

/// kNullOffsetReply.
struct NullOffsetReply {
  NullOffsetPhase phase;
  std::uint32_t length_ticks;         ///< as started
  technician::NullOffsetResult result;
  float offset_now_v;                 ///< the active valve.null_offset_v (included in the mean)
};

/// kJog payload: the jog velocity, m/s (sign: direction; 0: release).
struct JogRequest {
  float velocity_mps;
};

/// Encoders; pure, interrupt-safe.
constexpr Wire encode(const ValveTestStart& s) {
  return pack(technician_msg::kValveTestStart, [&](Writer& w) {
    w.f32(s.config.voltage_v);
    w.u32(s.config.duration_ticks);
    w.u32(s.config.settle_ticks);
    w.f32(s.config.travel_limit_m);
  });
}
constexpr Wire encode(const ValveTestReply& r) {
  return pack(technician_msg::kValveTestReply, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(r.phase));
    w.u32(r.result.ticks);
    w.f32(r.voltage_v);
    w.f32(r.result.travel_m);
    w.f32(r.result.velocity_mps);
    w.f32(r.result.gain_mps_per_v);
    w.u8(r.result.gain_valid ? 1 : 0);
    w.f32(r.valve_sign);
    w.u8(r.fault);
  });
}
constexpr Wire encode(const FaultDetailRead& r) {
  return pack(technician_msg::kFaultDetail, [&](Writer& w) { w.u8(r.index); });
}
constexpr Wire encode(const FaultDetail& d) {
  return pack(technician_msg::kFaultDetailReply, [&](Writer& w) {
    w.u8(d.index);
    w.u8(d.size);
    w.u8(d.code);
    w.u32(d.tick);
    w.f32(d.value);
    w.u8(d.position_known ? 1 : 0);
    w.f32(d.position_m);
    w.u8(d.monitor_enabled ? 1 : 0);
    w.f32(d.threshold);
    w.u8(d.reaction);
  });
}

constexpr Wire encode(const NullOffsetStart& s) {
  return pack(technician_msg::kNullOffsetStart, [&](Writer& w) { w.u32(s.ticks); });
}
constexpr Wire encode(const NullOffsetReply& r) {
  return pack(technician_msg::kNullOffsetReply, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(r.phase));
    w.u32(r.result.ticks);
    w.u32(r.length_ticks);
    w.f32(r.result.mean_v);
    w.f32(r.result.drift_m);
    w.u8(static_cast<std::uint8_t>((r.result.done ? 1 : 0) | (r.result.at_rest ? 2 : 0)));
    w.f32(r.offset_now_v);
  });
}

constexpr Wire encode(const JogRequest& j) {
  return pack(technician_msg::kJog, [&](Writer& w) { w.f32(j.velocity_mps); });
}

/// Decoders: false for another type or a wrong length; values unchecked.
constexpr bool decode(const Frame& f, JogRequest& out) {
  if (f.type != std::uint8_t(technician_msg::kJog)) return false;
  Reader r(f.payload, f.length);
  out.velocity_mps = r.f32();
  return r.done();
}
constexpr bool decode(const Frame& f, ValveTestStart& out) {
  if (f.type != std::uint8_t(technician_msg::kValveTestStart)) return false;
  Reader r(f.payload, f.length);
  out.config.voltage_v = r.f32();
  out.config.duration_ticks = r.u32();
  out.config.settle_ticks = r.u32();
  out.config.travel_limit_m = r.f32();
  return r.done();
}
constexpr bool decode(const Frame& f, ValveTestReply& out) {
  if (f.type != std::uint8_t(technician_msg::kValveTestReply)) return false;
  Reader r(f.payload, f.length);
  out.phase = static_cast<ValveTestPhase>(r.u8());
  out.result.ticks = r.u32();
  out.voltage_v = r.f32();
  out.result.travel_m = r.f32();
  out.result.velocity_mps = r.f32();
  out.result.gain_mps_per_v = r.f32();
  out.result.gain_valid = r.u8() != 0;
  out.valve_sign = r.f32();
  out.fault = r.u8();
  return r.done();
}
constexpr bool decode(const Frame& f, FaultDetailRead& out) {
  if (f.type != std::uint8_t(technician_msg::kFaultDetail)) return false;
  Reader r(f.payload, f.length);
  out.index = r.u8();
  return r.done();
}
constexpr bool decode(const Frame& f, FaultDetail& out) {
  if (f.type != std::uint8_t(technician_msg::kFaultDetailReply)) return false;
  Reader r(f.payload, f.length);
  out.index = r.u8();
  out.size = r.u8();
  out.code = r.u8();
  out.tick = r.u32();
  out.value = r.f32();
  out.position_known = r.u8() != 0;
  out.position_m = r.f32();
  out.monitor_enabled = r.u8() != 0;
  out.threshold = r.f32();
  out.reaction = r.u8();
  return r.done();
}

constexpr bool decode(const Frame& f, NullOffsetStart& out) {
  if (f.type != std::uint8_t(technician_msg::kNullOffsetStart)) return false;
  Reader r(f.payload, f.length);
  out.ticks = r.u32();
  return r.done();
}
constexpr bool decode(const Frame& f, NullOffsetReply& out) {
  if (f.type != std::uint8_t(technician_msg::kNullOffsetReply)) return false;
  Reader r(f.payload, f.length);
  out.phase = static_cast<NullOffsetPhase>(r.u8());
  out.result.ticks = r.u32();
  out.length_ticks = r.u32();
  out.result.mean_v = r.f32();
  out.result.drift_m = r.f32();
  const std::uint8_t flags = r.u8();
  out.result.done = (flags & 1) != 0;
  out.result.at_rest = (flags & 2) != 0;
  out.offset_now_v = r.f32();
  return r.done() && (flags & ~3u) == 0;
}

}  // namespace aquaservo::protocol
