// Protocol version 2: the device messages a master (PLC, PC, aquasim)
// drives an axis with: link mode, the control word and the status word,
// heartbeat, monitor configuration. Codecs in device_codec.h. Type codes
// 0x10..0x1F (replies | 0x80) belong to this group, so other message
// groups (motion, parameter sets) take their own ranges without clashing.
#pragma once

#include <cstdint>

#include "aquaservo/protocol/messages.h"

namespace aquaservo::protocol {

/// Message types of the device group.
namespace device {
inline constexpr Type kLinkMode{0x10};   ///< enter processor-in-the-loop ticks; reply kStatus
inline constexpr Type kControl{0x11};    ///< control word; reply kStatusReply
inline constexpr Type kHeartbeat{0x12};  ///< master is alive; reply kStatusReply
inline constexpr Type kMonitorSet{0x13}; ///< configure one monitor; reply kStatus
inline constexpr Type kMonitorGet{0x14}; ///< read one monitor's configuration; reply kMonitorReply
inline constexpr Type kStatusReply{0x91};
inline constexpr Type kMonitorReply{0x94};
}  // namespace device

/// Status values added by version 2 (kStatus detail as documented).
inline constexpr Status kBadState{7};  ///< not allowed in the present device state; detail = state
inline constexpr Status kBadVersion{8};  ///< frame of the legacy version; detail = kVersion

/// Device states, after the CiA 408 fluid-power profile. The value is the
/// profile's R/M/H/D pattern, so it is also the status word's low nibble:
/// bit 3 R (ready: no fault), bit 2 M (motion: setpoint followed),
/// bit 1 H (hold: loop closed), bit 0 D (device: configured).
enum class DeviceState : std::uint8_t {
  kInit = 0b1000,           ///< not configured; valve off
  kDisabled = 0b1001,       ///< valve enable off, DAC at the closed centre
  kHold = 0b1011,           ///< loop closed on the position captured at entry
  kActive = 0b1111,         ///< loop follows the commanded setpoint
  kFaultDisabled = 0b0001,  ///< a fault; valve off until reset
  kFaultHold = 0b0011,      ///< a fault; holding the position where it struck
  kFaultReaction = 0b0111,  ///< a fault's reaction is being taken
};

/// Status word bits above the state nibble.
namespace status_bits {
inline constexpr std::uint16_t kStateMask = 0x000F;     ///< DeviceState value
inline constexpr std::uint16_t kLimitTouched = 1u << 4;  ///< a stroke limit monitor tripped
inline constexpr std::uint16_t kFollowingError = 1u << 5;  ///< |r - y| outside its window
inline constexpr std::uint16_t kSetpointAck = 1u << 6;  ///< the last setpoint is being followed
inline constexpr std::uint16_t kLinkMode = 1u << 7;  ///< ticks come from host samples
inline constexpr std::uint16_t kLinkTimeout = 1u << 8;  ///< the link monitor tripped
inline constexpr std::uint16_t kLoopFault = 1u << 9;  ///< the loop latched a fault (see loop_fault)
}  // namespace status_bits

/// What the master asks for (control word).
enum class Request : std::uint8_t { kDisabled = 0, kHold = 1, kActive = 2 };

/// Control word: a state request, plus a fault reset that is honoured only
/// together with Request::kDisabled (the master lowers its request first;
/// no automatic re-enable).
struct ControlWord {
  Request request;
  bool fault_reset;
};

/// The device's answer to a control word or heartbeat.
struct DeviceStatus {
  std::uint16_t status_word;  ///< state nibble and status_bits
  std::uint8_t loop_fault;    ///< loop::Fault, 0 when none
  std::uint32_t tick;         ///< ticks run since reset (low 32 bits)
  float setpoint_m;           ///< setpoint the loop follows (hold position in HOLD)
  float position_m;           ///< last converted position
  std::int32_t valve_code;    ///< last DAC code written
};

/// Monitors a master can configure. Only kLink is served by this image's
/// application; the others belong to the supervisor's monitors and are
/// refused (kBadValue) until it provides them.
enum class MonitorId : std::uint8_t {
  kPosition = 1, kFrozen = 2, kInnovation = 3, kFollowing = 4, kStroke = 5, kValve = 6,
  kLink = 7, kTiming = 8,
};

/// Reaction taken when a monitor trips.
enum class Reaction : std::uint8_t { kHold = 1, kDisable = 2 };

/// One monitor's configuration (kMonitorSet, kMonitorReply).
struct MonitorConfig {
  MonitorId monitor;
  Reaction reaction;
  float threshold;               ///< monitor's unit; unused by kLink
  std::uint32_t debounce_ticks;  ///< kLink: the timeout, ticks (1 ms)
};

/// kMonitorGet payload.
struct MonitorGet {
  MonitorId monitor;
};

}  // namespace aquaservo::protocol
