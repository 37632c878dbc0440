// The firmware loop shell: read -> step -> write, once per tick.
//
// This is the only firmware code that touches the HAL. It validates every
// raw value before the control core sees it, converts codes with the
// backend's named scalings, and owns the valve-enable and watchdog policy.
#pragma once

#include <cstdint>

#include "aquaservo/core/config.h"
#include "aquaservo/core/controller.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/timing/timing_recorder.h"

namespace aquaservo::loop {

/// Why the loop is holding the valve in its safe state.
enum class Fault : std::uint8_t {
  kNone = 0,
  kNotConfigured,    ///< configure() has not succeeded yet
  kPositionRange,    ///< ADC code outside the converter's valid range
  kRatesMissing,     ///< measured estimator on a backend without rate sensors
  kRatesInvalid,     ///< velocity/acceleration sample NaN or beyond physical bounds
  kFaultCodes,       ///< not a fault: one past the last code (hosts check replies with it)
};

/// Physical bounds for the rate sensors: 10x the saturated piston speed
/// (Kqa * 10 V = 0.1 m/s) and far beyond any reachable acceleration.
inline constexpr float kMaxSensedVelocityMps = 1.0f;
inline constexpr float kMaxSensedAccelMps2 = 1000.0f;

/// How one axis is mounted, from its parameter set: where setpoints may go,
/// how the valve is wired and, optionally, the position sensor's own
/// scaling instead of the board's. The defaults are the compiled-in axis.
struct Axis {
  float setpoint_min_m = core::ConfigLimits::kMinPositionM;  ///< lowest accepted setpoint
  float setpoint_max_m = core::ConfigLimits::kMaxPositionM;  ///< highest accepted setpoint
  float valve_sign = 1.0f;  ///< +1, or -1 for a valve wired reversed (applied at the output)
  bool sensor_scale_given = false;  ///< true: position = sensor_offset_m + code x sensor_m_per_count
  float sensor_m_per_count = 0.0f;  ///< sensor scale when given
  float sensor_offset_m = 0.0f;     ///< sensor offset when given
};

/// Control loop bound to one HAL backend. Single-context: tick() runs in the
/// tick interrupt (target) or the simulator's step (host); configure() and
/// set_setpoint() must not preempt it.
template <hal::Backend B>
class ControlLoop {
 public:
  /// Binds the loop to its backend; the valve stays disabled until a
  /// successful configure() and the first valid sample.
  explicit ControlLoop(B& backend)
      : backend_(backend), adc_(backend.position_scale()), dac_(backend.valve_scale()),
        period_stamps_(backend.timestamp_hz() / hal::kTicksPerSecond) {
    backend_.set_valve_enabled(false);
    backend_.write_valve(dac_.zero_code);
  }

  /// Validates cfg and (re)starts the controller with it. Clears a latched
  /// fault. Builds gains in double: call before the tick runs, not from it.
  core::ConfigError configure(const core::ControllerConfig& cfg) {
    const core::ConfigError err = core::validate(cfg);
    if (err != core::ConfigError::kOk) return err;
    const core::StepGains<float> gains = core::make_step_gains<float>(cfg);
    if (!gains.ok) return core::ConfigError::kKalmanDesign;
    return configure(cfg, gains, Axis{});
  }

  /// As configure(cfg) with gains designed elsewhere (a checked parameter
  /// set, params::check_design) and that set's axis. cfg's positions are
  /// checked against the axis's setpoint range.
  core::ConfigError configure(const core::ControllerConfig& cfg, const core::StepGains<float>& gains,
                              const Axis& axis) {
    const core::ConfigError err = core::validate(cfg, axis.setpoint_min_m, axis.setpoint_max_m);
    if (err != core::ConfigError::kOk) return err;
    if (!gains.ok) return core::ConfigError::kKalmanDesign;
    controller_ = core::Controller<float>(cfg, gains);
    estimator_ = cfg.estimator;
    axis_ = axis;
    adc_ = backend_.position_scale();
    if (axis.sensor_scale_given) {
      adc_.metres_per_count = axis.sensor_m_per_count;
      adc_.offset_m = axis.sensor_offset_m;
    }
    fault_ = Fault::kNone;
    return err;
  }

  /// Moves the setpoint, metres; rejected (false) outside the axis's
  /// setpoint range (the stroke by default).
  bool set_setpoint(float r_m) {
    if (!core::in_range(r_m, axis_.setpoint_min_m, axis_.setpoint_max_m))
      return false;
    controller_.set_setpoint(r_m);
    return true;
  }

  /// One control period. A fault latches: valve to its closed centre and
  /// disabled until the next configure().
  void tick() { run(backend_.timestamp()); }

  /// One control period as tick(), also recording into timing() the
  /// wake-up latency against planned_start (backend timestamp units), the
  /// period since the previous timed tick and the compute time.
  void tick(std::uint32_t planned_start) {
    const std::uint32_t t0 = backend_.timestamp();
    const std::uint32_t end = run(t0) ? t0 + last_compute_stamps_ : backend_.timestamp();
    timing_.record(planned_start, t0, end);
  }

  /// Timing records of the timed ticks. read() them from any context that
  /// does not preempt the tick; add_missed()/reset() from the tick's context.
  timing::TimingRecorder& timing() { return timing_; }
  const timing::TimingRecorder& timing() const { return timing_; }

  /// Command and estimate of the last healthy tick.
  const core::Command<float>& last_command() const { return last_; }
  /// Converted sample the last healthy tick used.
  const core::Measurement<float>& last_measurement() const { return measurement_; }
  /// DAC code written by the last tick.
  std::int32_t last_valve_code() const { return valve_code_; }
  /// Compute time of the last healthy tick, in backend timestamp units.
  std::uint32_t last_compute() const { return last_compute_stamps_; }
  /// Latched fault, kNone while running.
  Fault fault() const { return fault_; }

 private:
  // The tick body from its start timestamp t0; false on a faulted tick.
  bool run(std::uint32_t t0) {
    const hal::SensorSample s = backend_.read_sensors();
    const Fault f = fault_ != Fault::kNone ? fault_ : check(s);
    if (f != Fault::kNone) {
      hold_safe(f);
      return false;
    }
    measurement_ = {hal::counts_to_metres(s.position_code, adc_), s.velocity_mps, s.accel_mps2};
    last_ = controller_.step(measurement_);
    // The sign is exact (x 1 or x -1): with the default +1 no bit changes.
    valve_code_ = hal::volts_to_counts(axis_.valve_sign * last_.valve_v, dac_);
    backend_.write_valve(valve_code_);
    backend_.set_valve_enabled(true);
    last_compute_stamps_ = backend_.timestamp() - t0;
    if (last_compute_stamps_ < period_stamps_) backend_.refresh_watchdog();
    return true;
  }

  Fault check(const hal::SensorSample& s) const {
    if (!hal::code_valid(s.position_code, adc_)) return Fault::kPositionRange;
    if (estimator_ != core::Estimator::kMeasured) return Fault::kNone;
    if (!s.rates_valid) return Fault::kRatesMissing;
    if (!core::in_range(s.velocity_mps, -kMaxSensedVelocityMps, kMaxSensedVelocityMps) ||
        !core::in_range(s.accel_mps2, -kMaxSensedAccelMps2, kMaxSensedAccelMps2))
      return Fault::kRatesInvalid;
    return Fault::kNone;
  }

  void hold_safe(Fault f) {
    fault_ = f;
    valve_code_ = dac_.zero_code;
    backend_.write_valve(valve_code_);
    backend_.set_valve_enabled(false);
  }

  B& backend_;
  hal::AdcScale adc_;
  hal::DacScale dac_;
  std::uint32_t period_stamps_;  // one control period in backend timestamp() units
  core::Controller<float> controller_{core::ControllerConfig{}};
  core::Estimator estimator_ = core::Estimator::kObserver;
  Axis axis_{};
  Fault fault_ = Fault::kNotConfigured;
  core::Measurement<float> measurement_{};
  core::Command<float> last_{};
  std::int32_t valve_code_ = 0;
  std::uint32_t last_compute_stamps_ = 0;  // backend timestamp() units
  timing::TimingRecorder timing_{period_stamps_};
};

}  // namespace aquaservo::loop
