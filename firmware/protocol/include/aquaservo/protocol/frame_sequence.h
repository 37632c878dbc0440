// Fresh frames only (issue 16): every frame that commands the target --
// a controller configuration, a sample or a supervised tick, a setpoint, a
// move, the control word and heartbeat, a monitor, supervisor-settings or
// parameter write, the fault-history clear, link mode, an identification
// start or abort, a valve test start or abort, a null-offset measurement,
// a jog -- carries a 32-bit
// sequence number after its payload (little-endian, the last 4 payload
// bytes). The target executes it only when the number is newer than the
// last one it executed (serial-number order, RFC 1982: (int32)(seq - last)
// > 0, so it wraps after 2^31 frames); a duplicate, an older or an
// out-of-order frame is refused with kStaleFrame and counted, and changes
// nothing. The hello reply tells a new master where the count stands.
// Requests that only read (hello, observe, monitor get, fault read,
// parameter get, bench, telemetry reads) carry none. Pure, constexpr.
#pragma once

#include <cstdint>

#include "aquaservo/protocol/device_codec.h"
#include "aquaservo/protocol/device_messages.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/ident_codec.h"
#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/protocol/messages.h"
#include "aquaservo/protocol/motion_codec.h"
#include "aquaservo/protocol/param_codec.h"
#include "aquaservo/protocol/supervisor_settings_codec.h"
#include "aquaservo/protocol/technician_codec.h"

namespace aquaservo::protocol {

/// Bytes of the sequence number after a commanding frame's payload.
inline constexpr std::size_t kSequenceBytes = 4;

/// Reply status of a refused duplicate, old or out-of-order frame; detail 0.
inline constexpr Status kStaleFrame{9};

/// Not a commanding type (command_length()).
inline constexpr std::uint8_t kNotSequenced = 0xFF;

/// Payload bytes of a commanding message before its sequence number
/// (every commanding message has a fixed layout), kNotSequenced for the
/// types that only read. A frame of another length carries no valid
/// number, so a malformed frame never spends one.
constexpr std::uint8_t command_length(std::uint8_t type) {
  const auto n = [](const Wire& w) { return w.bytes[3]; };
  switch (type) {
    case 0x02: return n(encode(core::ControllerConfig{}));                   // controller configuration
    case 0x03: return n(encode(Sample{}));                                   // unsupervised sample tick
    case 0x04: return n(encode(Setpoint{}));                                 // setpoint
    case 0x10: return 0;                                                     // link mode
    case 0x11: return n(encode(Control{}));                                  // control word
    case 0x12: return 0;                                                     // heartbeat
    case 0x13: return n(encode(MonitorWire{}));                              // monitor set
    case 0x16: return 0;                                                     // fault-history clear
    case 0x17: return n(encode(Tick{}));                                     // supervised tick
    case 0x20: return n(encode(ParamSetRequest{}));                          // parameter set
    case 0x21: return n(encode(ParamCommandRequest{}));                      // parameter command
    case 0x30: return n(encode(MoveTo{}));                                   // move
    case 0x40: return n(encode(IdentStart{}));                               // identification start
    case 0x41: return 0;                                                     // identification abort
    case 0x61: return n(encode(SupervisorSettings{}));                       // supervisor settings
    case 0x70: return n(encode(ValveTestStart{}));                           // valve test start (issue 19)
    case 0x71: return 0;                                                     // valve test abort
    case 0x76: return n(encode(NullOffsetStart{}));                          // null-offset measurement
    case 0x78: return n(encode(JogRequest{}));                               // jog (the master repeats it)
    default: return kNotSequenced;
  }
}

/// True for the types that command and so carry a sequence number.
constexpr bool sequenced(std::uint8_t type) { return command_length(type) != kNotSequenced; }

/// True when seq comes after last in serial-number order.
constexpr bool newer(std::uint32_t seq, std::uint32_t last) {
  return static_cast<std::int32_t>(seq - last) > 0;
}

/// w with seq appended to its payload (CRC recomputed); w unchanged when
/// its type carries no sequence number. An empty wire when the payload
/// would not fit. Host side and tests.
constexpr Wire with_sequence(const Wire& w, std::uint32_t seq) {
  if (w.size < kHeaderBytes + kCrcBytes || !sequenced(w.bytes[2])) return w;
  const std::size_t n = w.bytes[3];
  if (n + kSequenceBytes > kMaxPayload) return Wire{};
  std::uint8_t payload[kMaxPayload]{};
  for (std::size_t i = 0; i < n; ++i) payload[i] = w.bytes[kHeaderBytes + i];
  for (std::size_t i = 0; i < kSequenceBytes; ++i) payload[n + i] = static_cast<std::uint8_t>(seq >> (8 * i));
  return encode_frame(w.bytes[2], payload, n + kSequenceBytes, w.bytes[1]);
}

/// Takes the sequence number off a commanding frame: false (f unchanged)
/// when its length is not its message's plus kSequenceBytes.
constexpr bool take_sequence(Frame& f, std::uint32_t& seq) {
  const std::uint8_t n = command_length(f.type);
  if (n == kNotSequenced || f.length != n + kSequenceBytes) return false;
  const std::size_t at = f.length - kSequenceBytes;
  seq = 0;
  for (std::size_t i = 0; i < kSequenceBytes; ++i) seq |= static_cast<std::uint32_t>(f.payload[at + i]) << (8 * i);
  f.length = static_cast<std::uint8_t>(at);
  return true;
}

}  // namespace aquaservo::protocol
