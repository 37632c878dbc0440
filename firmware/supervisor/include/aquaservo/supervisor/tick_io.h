// What the supervisor is fed each tick and what it decides. Plain data:
// the loop shell fills TickInputs from the HAL, the link and the last
// controller step, and applies TickOutputs. Nothing here reads a clock or
// a peripheral.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/fault_code.h"
#include "aquaservo/supervisor/position_input.h"

namespace aquaservo::supervisor {

/// Facts of the board and loop, fixed while the supervisor runs; given by
/// the loop shell from the converter scaling and the timer, not by the master.
struct Platform {
  float position_lsb_m = 0.0f;        ///< one ADC count, metres (the converter scale)
  std::uint32_t period_stamps = 1;    ///< one control period in timestamp units
};

/// One tick's inputs. Estimator values come from the previous controller
/// step (the supervisor runs before this tick's step, so that its decision
/// applies to this tick's output).
struct TickInputs {
  std::uint32_t tick = 0;            ///< tick count of this period
  bool configured = false;           ///< a valid controller configuration is loaded
  // Master (link or scenario).
  std::uint16_t control_word = 0;    ///< latest control word, see ControlWord
  bool command_received = false;     ///< a valid command or heartbeat arrived since the last tick
  bool setpoint_received = false;    ///< a new setpoint arrived since the last tick
  float setpoint_m = 0.0f;           ///< that setpoint, metres (validated here)
  // Position sample of this tick.
  PositionInput position_input = PositionInput::kValid;  ///< the shell's verdict on the sample
  std::int32_t position_code = 0;    ///< raw ADC code
  float position_m = 0.0f;           ///< converted position; meaningful only when kValid
  // Estimator, previous step.
  float velocity_est_mps = 0.0f;     ///< estimated velocity x2
  bool innovation_valid = false;     ///< the estimator is the observer and has stepped
  float innovation_m = 0.0f;         ///< y - predicted y of the observer
  // Valve output of the previous tick and its read-back.
  std::int32_t dac_written_code = 0;   ///< code the loop wrote
  std::int32_t dac_readback_code = 0;  ///< code the converter reports
  bool enable_written = false;         ///< enable line as driven
  bool enable_readback = false;        ///< enable acknowledge as read back
  // Loop output of the previous tick.
  float valve_v = 0.0f;              ///< valve command the controller gave, volts, before the axis's
                                     ///< wiring sign (0 when the loop did not drive)
  bool move_running = false;         ///< the loop followed a profiled move's reference
  float move_reference_m = 0.0f;     ///< that reference r(t), metres; meaningful only when move_running
  // Timing of the previous tick.
  std::uint32_t compute_stamps = 0;  ///< compute time, timestamp units
  std::uint32_t missed_in_row = 0;   ///< ticks missed in a row before this one
  // End-of-stroke switches of this tick (hal/end_switches.h, end_switch.h).
  std::uint8_t end_switches = 0;     ///< bit 0: the stroke_min_m switch tripped, bit 1: stroke_max_m's
};

/// The tick's control word (bits 0-15), "command received" (bit 16) and
/// "setpoint received" (bit 24) in one 32-bit load: their bytes are
/// adjacent in TickInputs (asserted below). Supervisor::step's quiet check
/// reads them so.
inline std::uint32_t master_bytes(const TickInputs& in) {
  std::uint32_t w;
  __builtin_memcpy(&w, reinterpret_cast<const unsigned char*>(&in) + offsetof(TickInputs, control_word), 4);
  return w;
}
static_assert(offsetof(TickInputs, command_received) == offsetof(TickInputs, control_word) + 2 &&
                  offsetof(TickInputs, setpoint_received) == offsetof(TickInputs, control_word) + 3,
              "master_bytes() reads control word and the two flags as one little-endian word");
static_assert(sizeof(bool) == 1 && std::endian::native == std::endian::little);

/// One tick's decision.
struct TickOutputs {
  DeviceState state = DeviceState::kInit;  ///< state after this tick's transitions
  std::uint16_t status_word = 0;           ///< see StatusWord
  bool drive = false;                      ///< true: write the loop's output and enable the valve;
                                           ///< false: closed centre, enable off
  bool restart_estimator = false;          ///< re-prime the estimator at the present position first
  float setpoint_m = 0.0f;                 ///< setpoint the loop uses this tick, metres
  FaultCode fault_taken = FaultCode::kNone;  ///< fault that entered FAULT_REACTION this tick
  std::uint32_t cause_mask = 0;            ///< fault_bit() of every monitor violating now
};

}  // namespace aquaservo::supervisor
