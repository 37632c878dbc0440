// The device state machine's states and its two 16-bit words, after the
// CiA 408 fluid-power profile (status word 0x6041, control word 0x6040).
// Pure: constants and bit arithmetic only, interrupt-safe.
#pragma once

#include <cstdint>

namespace aquaservo::supervisor {

/// Device states. The wire value is the state's R M H D pattern (status
/// word bits 3..0), so a decoded byte can be checked with valid().
enum class DeviceState : std::uint8_t {
  kInit = 0b1000,           ///< power-up; waits for a valid configuration
  kDisabled = 0b1001,       ///< valve enable off, DAC at the closed centre
  kHold = 0b1011,           ///< loop on the hold setpoint captured at entry
  kActive = 0b1111,         ///< loop follows the commanded setpoint
  kFaultDisabled = 0b0001,  ///< fault: valve enable off, DAC at the closed centre
  kFaultHold = 0b0011,      ///< fault: loop on the position captured at the fault
  kFaultReaction = 0b0111,  ///< the tick a fault is taken; reaction output already applied
};

/// True when s is one of the seven states (a decoded byte may be anything).
constexpr bool valid(DeviceState s) {
  switch (s) {
    case DeviceState::kInit: case DeviceState::kDisabled: case DeviceState::kHold:
    case DeviceState::kActive: case DeviceState::kFaultDisabled:
    case DeviceState::kFaultHold: case DeviceState::kFaultReaction:
      return true;
  }
  return false;
}

/// True in the three fault states.
constexpr bool is_fault(DeviceState s) {
  return (static_cast<std::uint8_t>(s) & 0b1000u) == 0;
}

/// True where the loop drives the valve (enable on, DAC from the loop).
constexpr bool drives_valve(DeviceState s) {
  return s == DeviceState::kHold || s == DeviceState::kActive || s == DeviceState::kFaultHold;
}

/// Control word bits (master -> device).
///   bits 2..0 = M H D: xx1 DISABLED, x11 HOLD, 111 ACTIVE; D = 0 also asks
///   for DISABLED (the lowest request: INIT is never re-entered).
///   bit 3 = fault reset, acted on at its rising edge.
///   other bits reserved, must be 0 (the link refuses a word with them set).
struct ControlWord {
  static constexpr std::uint16_t kDisable = 1u << 0;     ///< D
  static constexpr std::uint16_t kHold = 1u << 1;        ///< H
  static constexpr std::uint16_t kActive = 1u << 2;      ///< M (device mode active)
  static constexpr std::uint16_t kFaultReset = 1u << 3;  ///< fault reset, rising edge
  static constexpr std::uint16_t kDefinedMask = 0x000F;  ///< every defined bit

  static constexpr std::uint16_t kRequestDisabled = kDisable;                 ///< 0b0001
  static constexpr std::uint16_t kRequestHold = kDisable | kHold;             ///< 0b0011
  static constexpr std::uint16_t kRequestActive = kDisable | kHold | kActive; ///< 0b0111
};

/// The state a control word asks for: kDisabled, kHold or kActive.
constexpr DeviceState requested_state(std::uint16_t control_word) {
  const std::uint16_t mhd = control_word & 0b111u;
  if (mhd == 0b111u) return DeviceState::kActive;
  if ((mhd & 0b011u) == 0b011u) return DeviceState::kHold;
  return DeviceState::kDisabled;
}

/// Status word bits (device -> master).
///   bits 3..0 = R M H D: the state's pattern (see DeviceState).
///   bit 8  = fault cause present: a monitor still sees its fault (a reset
///            would be refused).
///   bit 9  = ramp running (CiA 408; always 0: no ramp generator yet).
///   bit 10 = limit touched: the position is at or beyond a soft stroke
///            limit, or the last setpoint was refused for lying outside them.
///   bit 11 = control deviation: |r - y| outside the following-error window
///            this tick (warning before the debounce trips the fault).
///   bit 12 = setpoint acknowledged: the last setpoint received was
///            accepted and is the one the loop follows (0 after a refusal,
///            and after entering ACTIVE until a new setpoint is accepted).
struct StatusWord {
  static constexpr std::uint16_t kStateMask = 0x000F;          ///< R M H D
  static constexpr std::uint16_t kCausePresent = 1u << 8;      ///< fault cause still present
  static constexpr std::uint16_t kRampRunning = 1u << 9;       ///< reserved, 0
  static constexpr std::uint16_t kLimitTouched = 1u << 10;     ///< soft stroke limit
  static constexpr std::uint16_t kFollowingError = 1u << 11;   ///< control deviation
  static constexpr std::uint16_t kSetpointAck = 1u << 12;      ///< setpoint acknowledged
};

/// The state's R M H D bits as they sit in the status word.
constexpr std::uint16_t state_bits(DeviceState s) { return static_cast<std::uint16_t>(s); }

}  // namespace aquaservo::supervisor
