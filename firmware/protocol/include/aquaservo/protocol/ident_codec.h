// Link messages of the identification experiment (firmware/ident, run on
// the board by app::IdentService): start it with its settings, abort it,
// read how it stands. Group 0x40..0x4F (replies | 0x80); 0x10.. is the
// device group, 0x20.. parameters, 0x30.. motion, 0x50.. telemetry.
//
//   kIdentStart  0x40  {f32 hold, f32 amplitude, f32 bias, u32 bias_half_ticks,
//                       f32 bias_level_ratio, u32 bit_ticks, u32 duration_ticks, f32 stop_min,
//                       f32 stop_max, f32 limit, u32 seed}       -> kStatus
//   kIdentAbort  0x41  {}                                        -> kStatus
//   kIdentGet    0x42  {}                                        -> kIdentReply
//   kIdentReply  0xC2  {u8 phase, u32 ticks, u32 duration_ticks, u8 fault}
//
// Pure, constexpr; decoders check the layout only, the board validates the
// values (ident::check_start) and refuses with the reason.
#pragma once

#include <cstdint>

#include "aquaservo/ident/experiment.h"
#include "aquaservo/protocol/message_codec.h"

namespace aquaservo::protocol {

/// Message types of the identification group.
namespace ident_msg {
inline constexpr Type kStart{0x40};  ///< arm the experiment (DISABLED only); reply kStatus
inline constexpr Type kAbort{0x41};  ///< stop it (valve to the closed centre, DISABLED); reply kStatus
inline constexpr Type kGet{0x42};    ///< how it stands; reply kReply
inline constexpr Type kReply{0xC2};
}  // namespace ident_msg

/// Where the board's experiment stands (kIdentReply phase byte).
enum class IdentPhase : std::uint8_t {
  kIdle = 0,       ///< none armed since reset
  kArmed = 1,      ///< accepted; runs from the first tick the master requests ACTIVE
  kRunning = 2,    ///< driving the valve
  kDone = 3,       ///< duration elapsed; DISABLED
  kStopped = 4,    ///< the position left the stop window; DISABLED
  kAborted = 5,    ///< abort request, or the master lowered its request; DISABLED
  kFault = 6,      ///< a monitor tripped: the supervisor's reaction (fault in `fault`)
};

/// Start request: the experiment's settings (ident::IdentConfig; its
/// soft_min_m / soft_max_m are the stop window).
struct IdentStart {
  ident::IdentConfig config;
};

/// Reply to kIdentGet.
struct IdentReply {
  IdentPhase phase;
  std::uint32_t ticks;           ///< experiment ticks driven so far
  std::uint32_t duration_ticks;  ///< of the armed (or last) experiment
  std::uint8_t fault;            ///< supervisor::FaultCode that stopped it (kFault), else 0
};

/// Encoders; pure, interrupt-safe.
constexpr Wire encode(const IdentStart& s) {
  const ident::IdentConfig& c = s.config;
  return pack(ident_msg::kStart, [&](Writer& w) {
    w.f32(c.hold_m);
    w.f32(c.amplitude_v);
    w.f32(c.bias_v);
    w.u32(c.bias_half_ticks);
    w.f32(c.bias_level_ratio);
    w.u32(c.bit_ticks);
    w.u32(c.duration_ticks);
    w.f32(c.soft_min_m);
    w.f32(c.soft_max_m);
    w.f32(c.limit_v);
    w.u32(c.seed);
  });
}
constexpr Wire encode(const IdentReply& r) {
  return pack(ident_msg::kReply, [&](Writer& w) {
    w.u8(static_cast<std::uint8_t>(r.phase));
    w.u32(r.ticks);
    w.u32(r.duration_ticks);
    w.u8(r.fault);
  });
}

/// Decoders: false for another type or a wrong length; values unchecked.
constexpr bool decode(const Frame& f, IdentStart& out) {
  if (f.type != std::uint8_t(ident_msg::kStart)) return false;
  Reader r(f.payload, f.length);
  ident::IdentConfig& c = out.config;
  c.hold_m = r.f32();
  c.amplitude_v = r.f32();
  c.bias_v = r.f32();
  c.bias_half_ticks = r.u32();
  c.bias_level_ratio = r.f32();
  c.bit_ticks = r.u32();
  c.duration_ticks = r.u32();
  c.soft_min_m = r.f32();
  c.soft_max_m = r.f32();
  c.limit_v = r.f32();
  c.seed = r.u32();
  return r.done();
}
constexpr bool decode(const Frame& f, IdentReply& out) {
  if (f.type != std::uint8_t(ident_msg::kReply)) return false;
  Reader r(f.payload, f.length);
  out.phase = static_cast<IdentPhase>(r.u8());
  out.ticks = r.u32();
  out.duration_ticks = r.u32();
  out.fault = r.u8();
  return r.done();
}

}  // namespace aquaservo::protocol
