// What the loop shell hands the supervisor besides the sample: the
// master's side of a tick, and the valve read-back of backends that have
// one. Pure helpers; the shell stays read -> step -> write.
#pragma once

#include <cstdint>

#include "aquaservo/core/config.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/supervisor/position_input.h"

namespace aquaservo::loop {

/// The master's side of one supervised tick (link or scenario), and the
/// board's count of missed ticks.
struct MasterInputs {
  std::uint16_t control_word = 0;  ///< latest control word (supervisor::ControlWord)
  bool command_received = false;   ///< a valid command or heartbeat since the last tick
  bool setpoint_received = false;  ///< a new setpoint since the last tick
  float setpoint_m = 0.0f;         ///< that setpoint, metres
  std::uint32_t missed_in_row = 0; ///< ticks missed in a row before this one
};

/// The backend's valve read-back, or what was written where it has none.
template <class B>
hal::ValveReadback valve_readback(const B& b, std::int32_t written, bool enabled) {
  if constexpr (requires { { b.valve_readback() } -> std::same_as<hal::ValveReadback>; })
    return b.valve_readback();
  else if constexpr (requires { { b.output_readback() } -> std::same_as<hal::ValveReadback>; })
    return b.output_readback();  // a board whose observe reply has another shape (QEMU)
  else
    return {written, enabled};
}

/// Physical bounds for the rate sensors: 10x the saturated piston speed
/// (Kqa * 10 V = 0.1 m/s) and far beyond any reachable acceleration.
inline constexpr float kMaxSensedVelocityMps = 1.0f;
inline constexpr float kMaxSensedAccelMps2 = 1000.0f;

/// The shell's verdict on a sample: converter range, then (measured
/// estimator only) the rate sensors. Pure, interrupt-safe.
constexpr supervisor::PositionInput sample_verdict(const hal::SensorSample& s,
                                                   const hal::AdcScale& adc, core::Estimator e) {
  using supervisor::PositionInput;
  if (!hal::code_valid(s.position_code, adc)) return PositionInput::kRange;
  if (e != core::Estimator::kMeasured) return PositionInput::kValid;
  if (!s.rates_valid ||
      !core::in_range(s.velocity_mps, -kMaxSensedVelocityMps, kMaxSensedVelocityMps) ||
      !core::in_range(s.accel_mps2, -kMaxSensedAccelMps2, kMaxSensedAccelMps2))
    return PositionInput::kRatesInvalid;
  return PositionInput::kValid;
}

}  // namespace aquaservo::loop
