// Protocol version 2: the device messages a master (PLC, PC, aquasim)
// drives an axis with: link mode, the control word and the status word,
// heartbeat, supervised ticks, monitor configuration, fault history.
// Codecs in device_codec.h. Type codes 0x10..0x1F (replies | 0x80) belong
// to this group, so other message groups (motion, parameter sets) take
// their own ranges without clashing. The words' bits are the supervisor's
// (firmware/supervisor/.../device_state.h, CiA 408).
#pragma once

#include <cstdint>

#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/protocol/messages.h"
#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/fault_code.h"

namespace aquaservo::protocol {

/// Message types of the device group.
namespace device {
inline constexpr Type kLinkMode{0x10};    ///< enter host-paced ticks (link mode); reply kStatus
inline constexpr Type kControl{0x11};     ///< control word; reply kStatusReply
inline constexpr Type kHeartbeat{0x12};   ///< master is alive; reply kStatusReply
inline constexpr Type kMonitorSet{0x13};  ///< configure one monitor; reply kStatus
inline constexpr Type kMonitorGet{0x14};  ///< read one monitor's configuration; reply kMonitorReply
inline constexpr Type kFaultRead{0x15};   ///< one fault history entry; reply kFaultReply
inline constexpr Type kFaultClear{0x16};  ///< clear the fault history; reply kStatus
inline constexpr Type kTick{0x17};        ///< link mode: one supervised tick; reply kTickReply
inline constexpr Type kStatusReply{0x91};
inline constexpr Type kMonitorReply{0x94};
inline constexpr Type kFaultReply{0x95};
inline constexpr Type kTickReply{0x97};
}  // namespace device

/// Status values added by version 2 (kStatus detail as documented).
inline constexpr Status kBadState{7};    ///< not allowed in the present device state; detail = state
inline constexpr Status kBadVersion{8};  ///< frame of the legacy version; detail = kVersion

/// Status word bits the link adds above the supervisor's (bits 0..12).
inline constexpr std::uint16_t kStatusLinkMode = 1u << 13;  ///< ticks come from host frames
/// Link mode: the host fell silent for the link timeout; the request is
/// held lowered until a fault reset with the request lowered.
inline constexpr std::uint16_t kStatusLinkLost = 1u << 14;

/// Control word (supervisor::ControlWord bits; reserved bits must be 0).
struct Control {
  std::uint16_t word;
};

/// The device's answer to a control word or heartbeat.
struct DeviceStatus {
  std::uint16_t status_word;  ///< supervisor::StatusWord bits, plus kStatusLinkMode
  std::uint32_t tick;         ///< supervised ticks run since reset (low 32 bits)
  float setpoint_m;           ///< setpoint the loop used on the last tick
  float position_m;           ///< last converted position
  std::int32_t valve_code;    ///< last DAC code written
  std::uint8_t history_size;  ///< entries in the fault history, 0..8
};

/// One monitor's configuration (kMonitorSet, kMonitorReply); the monitor's
/// units are those of supervisor::SupervisorConfig.
struct MonitorWire {
  supervisor::Monitor monitor;
  bool enabled;
  supervisor::Reaction reaction;
  float threshold;
  std::uint16_t debounce_ticks;
};

/// kMonitorGet payload.
struct MonitorGet {
  supervisor::Monitor monitor;
};

/// kFaultRead payload: entry index, 0 = newest.
struct FaultRead {
  std::uint8_t index;
};

/// One fault history entry (kFaultReply).
struct FaultReply {
  std::uint8_t index;          ///< as asked
  std::uint8_t size;           ///< entries held, 0..8 (index >= size: an empty record)
  std::uint32_t total;         ///< faults recorded since the last clear
  supervisor::FaultCode code;  ///< what tripped
  std::uint32_t tick;          ///< supervised tick at which it tripped
  float value;                 ///< the monitored value that tripped it
};

/// Link mode: one supervised tick with the master's side of it (kTick).
struct Tick {
  std::uint32_t seq;           ///< echoed in the reply
  hal::SensorSample sensors;   ///< the tick's sample
  std::uint16_t control_word;  ///< the master's control word for this tick
  bool command_received;       ///< the master spoke since the last tick (heartbeat)
  bool setpoint_received;      ///< setpoint_m is new
  float setpoint_m;            ///< the master's setpoint, metres
};

/// What a supervised tick decided and wrote (kTickReply).
struct TickReply {
  std::uint32_t seq;
  std::int32_t valve_code;     ///< DAC code written
  bool valve_enabled;          ///< enable line as the loop drove it
  float estimate[3];           ///< the controller's estimate
  float setpoint_m;            ///< the supervisor's setpoint: what the loop followed, the position where it did not drive
  std::uint16_t status_word;   ///< after the tick
  supervisor::FaultCode fault_taken;  ///< fault that entered FAULT_REACTION this tick
  std::uint32_t compute;       ///< tick compute time, timestamp units
};

}  // namespace aquaservo::protocol
