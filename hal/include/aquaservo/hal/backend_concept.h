// The HAL facade: what every backend must provide to run the control loop.
//
// A backend is a class; exactly one is linked into each binary and named
// by CMake (aquaservo_add_executable(... BACKEND <name>)), which also puts
// that backend's <aquaservo/hal/backend.h> on the include path. Firmware
// code is written against this concept and never tests which board it is.
#pragma once

#include <concepts>
#include <cstdint>

#include "aquaservo/hal/converters.h"

namespace aquaservo::hal {

/// Time in control ticks since the backend started. Timeouts and periods
/// are written in ticks, never in wall time.
using Tick = std::uint64_t;

/// Control period in ticks per second: the loop runs at 1 kHz.
inline constexpr std::uint32_t kTicksPerSecond = 1000;

/// One tick's sensor reading, raw.
struct SensorSample {
  std::int32_t position_code;  ///< position ADC code, see position_scale()
  float velocity_mps;          ///< velocity sensor, SI; valid only if rates_valid
  float accel_mps2;            ///< acceleration sensor, SI; valid only if rates_valid
  bool rates_valid;            ///< the board has velocity/acceleration sensors
};

/// Read-back of the valve outputs: the code the DAC actually outputs and the
/// valve card's enable acknowledge. Optional: a backend that has them
/// provides `ValveReadback valve_readback() const` (or `output_readback()`
/// where valve_readback() is the board's observe reply); the loop shell checks
/// them against what it wrote (supervisor valve-output monitor) and, on a
/// backend without them, monitors nothing there.
struct ValveReadback {
  std::int32_t code;  ///< DAC output code as read back
  bool enabled;       ///< enable acknowledge as read back
  /// Counts by which a healthy read-back may differ from the code written:
  /// 0 for a register read-back; a measured one (an ADC sampling the DAC's
  /// pin) states its converters' worst-case error. The valve-output monitor
  /// adds it to its configured threshold.
  std::int32_t tolerance = 0;
};

/// What a backend must provide. Every call is made from the loop's context
/// (the tick interrupt on a target) and must return without blocking.
template <class B>
concept Backend = requires(B& b, const B& cb, std::int32_t code, bool on) {
  /// Samples the sensors for the current tick (ADC result of this period).
  { b.read_sensors() } -> std::same_as<SensorSample>;
  /// Writes the valve DAC code; takes effect for the coming period.
  { b.write_valve(code) } -> std::same_as<void>;
  /// Drives the valve-card enable line. Off at reset and on every fault.
  { b.set_valve_enabled(on) } -> std::same_as<void>;
  /// Refreshes the watchdog; called only by a tick that met its deadline.
  { b.refresh_watchdog() } -> std::same_as<void>;
  /// Current tick count.
  { cb.now_ticks() } -> std::same_as<Tick>;
  /// Free-running timestamp for compute-time measurement, in
  /// timestamp_hz() units (CPU cycles on a target, ns on a host).
  { cb.timestamp() } -> std::same_as<std::uint32_t>;
  { cb.timestamp_hz() } -> std::same_as<std::uint32_t>;
  /// Scalings of the converters behind the codes.
  { cb.position_scale() } -> std::same_as<AdcScale>;
  { cb.valve_scale() } -> std::same_as<DacScale>;
};

}  // namespace aquaservo::hal
