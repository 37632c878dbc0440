// The firmware loop shell: read -> step -> write, once per tick.
//
// This is the only firmware code that touches the HAL. It validates every
// raw value before the control core sees it, converts codes with the
// backend's named scalings, and owns the valve-enable and watchdog policy.
#pragma once

#include <bit>
#include <cstdint>
#include <type_traits>

#include "aquaservo/core/config.h"
#include "aquaservo/core/controller.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/end_switches.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/hal/memory_sizes.h"
#include "aquaservo/ident/experiment.h"
#include "aquaservo/motion/generator.h"
#include "aquaservo/loop/axis.h"
#include "aquaservo/loop/fixed_step.h"
#include "aquaservo/loop/supervisor_io.h"
#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/innovation_bound.h"
#include "aquaservo/supervisor/supervisor.h"
#include "aquaservo/technician/valve_test.h"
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

/// Control loop bound to one HAL backend. Single-context: tick() runs in the
/// tick interrupt (target) or the simulator's step (host); configure() and
/// set_setpoint() must not preempt it. T is the controller's scalar: float
/// (the M4F's FPU, the default), double (the host reference) or StepFixed
/// (fixed_step.h, FPU-less cores); the interface stays in float SI units.
template <hal::Backend B, class T = float>
class ControlLoop {
  static constexpr bool kFloat = std::is_same_v<T, float>;
  // StepFixed: configure() checks the design's bounds against the derived
  // format (fixed_step.h); float and double hold any design's numbers.
  static constexpr bool kFixed = std::is_same_v<T, StepFixed>;

 public:
  /// The timing records, at the resolution the board's RAM allows.
  using TimingRecorder = timing::BasicTimingRecorder<hal::memory_sizes<B>::kTimingSubBits>;

  /// Binds the loop to its backend; the valve stays disabled until a
  /// successful configure() and the first valid sample.
  explicit ControlLoop(B& backend)
      : backend_(backend), adc_(backend.position_scale()), dac_(backend.valve_scale()),
        period_stamps_(backend.timestamp_hz() / hal::kTicksPerSecond) {
    backend_.set_valve_enabled(false);
    backend_.write_valve(dac_.zero_code);
    set_scalings();
  }

  /// Validates cfg and (re)starts the controller with it. Clears a latched
  /// fault. Builds gains in double: call before the tick runs, not from it.
  core::ConfigError configure(const core::ControllerConfig& cfg) {
    return configure(cfg, core::kDesign);
  }

  /// As configure(cfg), with the gains taken from design (a plant other
  /// than the nominal one, e.g. identified; design.ok must hold).
  core::ConfigError configure(const core::ControllerConfig& cfg, const core::DesignTables& design) {
    const core::ConfigError err = core::validate(cfg);
    if (err != core::ConfigError::kOk) return err;
    const core::StepGains<T> gains = core::make_step_gains<T>(cfg, design);
    if (!gains.ok) return core::ConfigError::kKalmanDesign;
    if constexpr (kFixed) {
      if (!step_fits(core::make_step_gains<double>(cfg, design), static_cast<double>(cfg.kp_v_per_m)))
        return core::ConfigError::kFixedRange;
    }
    return configure(cfg, gains, Axis{}, false);
  }

  /// As configure(cfg) with gains designed elsewhere (a checked parameter
  /// set, params::check_design) and that set's axis. cfg's positions are
  /// checked against the axis's setpoint range; the supervisor takes the
  /// axis's end stops and soft limits (apply_stroke()).
  core::ConfigError configure(const core::ControllerConfig& cfg, const core::StepGains<float>& gains,
                              const Axis& axis) {
    if constexpr (kFloat) {
      return configure(cfg, gains, axis, true);
    } else {
      // The set's float gains in T: the step then runs the very gains the
      // float loop would (configure time, a float -> T rounding).
      if constexpr (kFixed) {
        if (!step_fits(core::cast_gains<double>(gains), static_cast<double>(cfg.kp_v_per_m)))
          return core::ConfigError::kFixedRange;
      }
      return configure(cfg, core::cast_gains<T>(gains), axis, true);
    }
  }

  /// The axis of the last successful configure().
  const Axis& axis() const { return axis_; }

  /// Output gate of the unsupervised tick: on (the default, as the
  /// simulator and the contract use the loop) the tick drives the valve;
  /// off, it still reads, checks and converts the sample but holds the
  /// valve disabled at the closed centre and does not step the controller.
  /// (The supervised tick's gate is the device state.) Main context with
  /// ticks masked (or no tick source).
  void set_drive(bool on) { drive_ = on; }
  /// True while set_drive(true).
  bool drive() const { return drive_; }

  /// False: the tick still writes its valve codes but never raises the
  /// valve enable (a real board in link mode, whose plant is on the host).
  /// Main context with ticks masked.
  void allow_enable(bool allowed) { enable_allowed_ = allowed; }

  /// Valve disabled at the closed centre now, from the main context (a
  /// link timeout where no tick will come). Ticks masked or none.
  void drive_safe_now() {
    drive_ = false;
    valve_code_ = dac_.zero_code;
    backend_.write_valve(valve_code_);
    backend_.set_valve_enabled(false);
  }

  /// Moves the setpoint, metres; rejected (false) outside the stroke. A
  /// plain step: the paper's law, any profiled move is abandoned.
  bool set_setpoint(float r_m) {
    if (!in_stroke(r_m)) return false;
    controller_.set_setpoint(to_t(r_m));
    set_mode_setpoint(r_m);
    setpoint_m_ = r_m;
    return true;
  }

  /// Profiled move to target_m (metres) under limits l: the generator
  /// plans from its current reference state (from rest at the current
  /// setpoint, or the last streamed position, if no move runs) and each
  /// tick feeds its reference state and feedforward to the controller. Rejected (false) when the target is
  /// outside the stroke, a limit outside motion::LimitRanges, or the
  /// running move already faster than the new limits allow. Main context,
  /// tick masked (planning takes ~40 profile evaluations).
  bool move_to(float target_m, const motion::Limits& l) {
    if (!in_stroke(target_m) || !motion::valid(l)) return false;
    if (mode_ != Mode::kProfiled) generator_.hold(streamed_.position_m);
    const core::Reference<T>& r = generator_.reference();
    if (!core::in_range(to_float(r.velocity_mps), -l.velocity_mps, l.velocity_mps) ||
        !core::in_range(to_float(r.accel_mps2), -l.accel_mps2, l.accel_mps2))
      return false;
    generator_.move_to(target_m, l);
    mode_ = Mode::kProfiled;
    setpoint_m_ = target_m;
    return true;
  }

  /// One tick's reference state from an outside source (a host streaming a
  /// sine or a recorded trajectory): followed with feedforward on the next
  /// tick. Rejected (false) when the position is outside the stroke or a
  /// rate is not finite. Ends a profiled move.
  bool set_reference(const core::Reference<float>& ref) {
    if (!in_stroke(ref.position_m) || !finite(ref.velocity_mps) || !finite(ref.accel_mps2) ||
        !finite(ref.jerk_mps3))
      return false;
    streamed_ = ref;
    if constexpr (!kFloat) streamed_t_ = to_t(ref);
    mode_ = Mode::kStreamed;
    setpoint_m_ = ref.position_m;
    return true;
  }

  /// Reference state the last tick followed (the setpoint at rest for the
  /// paper's law).
  /// (For T other than float: a float copy.)
  std::conditional_t<kFloat, const core::Reference<float>&, core::Reference<float>> reference() const {
    if constexpr (kFloat) {
      return mode_ == Mode::kProfiled ? generator_.reference() : streamed_;
    } else {
      if (mode_ != Mode::kProfiled) return streamed_;
      const core::Reference<T>& r = generator_.reference();
      return {to_float(r.position_m), to_float(r.velocity_mps), to_float(r.accel_mps2), to_float(r.jerk_mps3)};
    }
  }

  /// The generator (its reference, plan and limits) for reports.
  const motion::GeneratorT<T>& generator() const { return generator_; }

  /// The setpoint the controller follows, metres.
  float setpoint() const { return setpoint_m_; }

  /// One control period. A fault latches: valve to its closed centre and
  /// disabled until the next configure().
  void tick() { run(backend_.timestamp()); }

  /// One supervised control period: the device state machine and monitors
  /// (docs/supervisor.md) decide, from m, the sample and the last step,
  /// whether the loop drives the valve and on which setpoint.
  supervisor::TickOutputs tick(const MasterInputs& m) {
    const std::uint32_t t0 = backend_.timestamp();
    const hal::SensorSample s = backend_.read_sensors();
    const hal::ValveReadback rb = valve_readback(backend_, valve_code_, enabled_);
    // The supervisor's inputs live in the loop and are updated in place
    // (no 80-byte temporary per tick); the estimator, valve and move
    // fields still hold what the previous tick left there.
    supervisor::TickInputs& in = sup_in_;
    in.tick = ticks_++;
    in.configured = fault_ != Fault::kNotConfigured;
    in.control_word = m.control_word;
    in.command_received = m.command_received;
    in.setpoint_received = m.setpoint_received;
    in.setpoint_m = m.setpoint_m;
    in.position_input = sample_verdict(s, adc_, estimator_);
    in.position_code = s.position_code;
    in.end_switches = hal::end_switch_bits(hal::read_end_switches(backend_));  // with the sample
    const bool valid = in.position_input == supervisor::PositionInput::kValid;
    if (valid) measurement_ = measure(s);
    in.position_m = position_float();
    // A measured read-back (an ADC on the DAC's pin) within its converters'
    // worst-case error of the code written is that code: the tolerance is
    // a floor under the monitor's configured threshold, and a healthy tick
    // stays the supervisor's quiet tick.
    const std::int32_t rb_diff = rb.code - in.dac_written_code;
    in.dac_readback_code = rb_diff <= rb.tolerance && rb_diff >= -rb.tolerance ? in.dac_written_code : rb.code;
    in.enable_readback = rb.enabled;
    in.compute_stamps = last_compute_stamps_;
    in.missed_in_row = m.missed_in_row;
    const supervisor::TickOutputs out = supervisor_.step(in);
    const bool drive = out.drive && valid;
    enabled_ = drive && enable_allowed_;
    valve_code_ = dac_.zero_code;
    in.valve_v = 0.0f;
    in.move_running = false;
    if (drive && (experiment_ != nullptr || valve_test_ != nullptr) && !supervisor::is_fault(out.state)) {
      // The identification experiment (or the technician's valve test)
      // stands in for the controller (HOLD/ACTIVE only; a fault reaction
      // is the controller's again). No estimator runs: the monitors get
      // its command (the valve direction is checked on it too) and no
      // velocity or innovation.
      const float u_v = experiment_ != nullptr ? experiment_->step(position_float()).valve_v
                                               : valve_test_->step(position_float());
      valve_code_ = hal::volts_to_counts(axis_.valve_sign * u_v, dac_);
      experiment_drove_ = true;
      in.valve_v = u_v;
      in.velocity_est_mps = 0.0f;
      in.innovation_m = 0.0f;
    } else if (drive) {
      // After the experiment the estimator's state is stale: re-prime it.
      if (out.restart_estimator || experiment_drove_) controller_.restart();
      experiment_drove_ = false;
      setpoint_m_ = out.setpoint_m;
      if (mode_ == Mode::kProfiled && out.setpoint_m == generator_.plan().target_m) {
        // A move_to() whose target the supervisor drives on: follow it
        // (paced by the position read), and let the following-error
        // monitor compare against r(t).
        last_ = controller_.step(measurement_, generator_.step(measurement_.position_m));
        in.move_running = generator_.moving();  // at rest on the target: the setpoint again
        in.move_reference_m = to_float(generator_.reference().position_m);
      } else if (mode_ == Mode::kStreamed && out.setpoint_m == streamed_.position_m) {
        // A streamed reference (set_reference()) whose position the master
        // sent as the setpoint the supervisor accepted: follow it with its
        // feedforward; the following-error monitor compares against it.
        last_ = controller_.step(measurement_, streamed_ref());
        in.move_running = true;
        in.move_reference_m = streamed_.position_m;
      } else {
        if (mode_ != Mode::kSetpoint) set_mode_setpoint(out.setpoint_m);  // HOLD, a new setpoint
        controller_.set_setpoint(trim(out.setpoint_m));
        last_ = controller_.step(measurement_);
      }
      in.valve_v = to_float(last_.valve_v);
      in.velocity_est_mps = to_float(last_.estimate(1, 0));
      in.innovation_m = to_float(last_.innovation_m);
      valve_code_ = to_counts(valve_out(last_.valve_v));
    }
    in.innovation_valid = !experiment_drove_ && estimator_ == core::Estimator::kObserver;
    in.dac_written_code = valve_code_;
    in.enable_written = enabled_;
    backend_.write_valve(valve_code_);
    backend_.set_valve_enabled(enabled_);
    last_compute_stamps_ = backend_.timestamp() - t0;
    if (last_compute_stamps_ < period_stamps_) backend_.refresh_watchdog();
    return out;
  }

  /// The supervised tick, also recording into timing() as tick(planned_start).
  supervisor::TickOutputs tick(const MasterInputs& m, std::uint32_t planned_start) {
    const std::uint32_t t0 = backend_.timestamp();
    const supervisor::TickOutputs out = tick(m);
    timing_.record(planned_start, t0, t0 + last_compute_stamps_);
    return out;
  }

  /// The identification experiment (app::IdentService) in place of the
  /// controller: while set, a supervised tick whose supervisor drives the
  /// valve in HOLD or ACTIVE writes e's step on the measured position
  /// (times the valve sign) instead of the controller's. The estimator is
  /// not stepped meanwhile: its last command is cleared, so the monitors
  /// see no estimated velocity and no innovation. nullptr ends it. Main
  /// context with ticks masked, or from the tick context between ticks.
  void set_experiment(ident::IdentExperiment* e) {
    experiment_ = e;
    if (e != nullptr) last_ = core::Command<T>{};
  }

  /// The technician's valve test (app::TechnicianService) in place of the
  /// controller, exactly as set_experiment() (an experiment set wins).
  /// nullptr ends it. Main context with ticks masked, or the tick context.
  void set_valve_test(technician::ValveTest* t) {
    valve_test_ = t;
    if (t != nullptr) last_ = core::Command<T>{};
  }

  /// Supervised ticks run so far.
  std::uint32_t supervised_ticks() const { return ticks_; }
  /// Enable line as the last supervised tick drove it.
  bool valve_enabled() const { return enabled_; }

  /// The supervisor of the supervised tick: configure() its monitors,
  /// read its state and fault history, clear_history(). Between ticks only.
  supervisor::Supervisor& supervisor() { return supervisor_; }
  const supervisor::Supervisor& supervisor() const { return supervisor_; }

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
  TimingRecorder& timing() { return timing_; }
  const TimingRecorder& timing() const { return timing_; }

  /// The last controller command as the valve got it before the wiring
  /// sign: direction and overlap compensation and the null offset applied
  /// (what the technician's null-offset measurement averages). Volts.
  float last_output_v() const { return axis_.valve_sign * to_float(valve_out(last_.valve_v)); }

  /// Command and estimate of the last healthy tick.
  const core::Command<T>& last_command() const { return last_; }
  /// Converted sample the last healthy tick used.
  const core::Measurement<T>& last_measurement() const { return measurement_; }
  /// DAC code written by the last tick.
  std::int32_t last_valve_code() const { return valve_code_; }
  /// Compute time of the last healthy tick, in backend timestamp units.
  std::uint32_t last_compute() const { return last_compute_stamps_; }
  /// Latched fault, kNone while running.
  Fault fault() const { return fault_; }

 private:
  // configure(cfg, gains, axis); set_stroke: the supervisor takes the
  // axis's stroke and soft limits (a parameter set's axis).
  core::ConfigError configure(const core::ControllerConfig& cfg, const core::StepGains<T>& gains,
                              const Axis& axis, bool set_stroke) {
    const core::ConfigError err = core::validate(cfg, axis.setpoint_min_m, axis.setpoint_max_m);
    if (err != core::ConfigError::kOk) return err;
    if (!gains.ok) return core::ConfigError::kKalmanDesign;
    hal::AdcScale adc = backend_.position_scale();
    if (axis.sensor_scale_given) {
      adc.metres_per_count = axis.sensor_m_per_count;
      adc.offset_m = axis.sensor_offset_m;
    }
    // A parameter set's stroke must lie inside what the sensor can read
    // (within kSensorSpanSlackM): beyond its last code a reading would
    // stick at the end of its range while the piston goes on.
    if (set_stroke && !spans(adc, axis)) return core::ConfigError::kSensorSpan;
    axis_ = axis;
    adc_ = adc;
    set_scalings();
    controller_ = core::Controller<T>(cfg, gains);
    // The supervision observer runs the model of this design, whatever the
    // estimator (issue 16); a Kalman design's assumed noise joins the
    // declared one in the residual's noise floor.
    supervisor_.set_model(supervisor::plant_model(
        gains, cfg.observer_gain == core::ObserverGain::kKalman ? static_cast<double>(cfg.design_noise_std_m) : 0.0));
    supervisor::SupervisorConfig sc = supervisor_.config();
    // The stroke the supervisor watches is the axis's. A plain configure()
    // (the compiled-in axis) keeps soft limits a master has set, unless a
    // parameter set had changed the end stops: then the compiled-in ones
    // come back with their soft limits.
    if (set_stroke || sc.stroke_min_m != axis.stroke_min_m || sc.stroke_max_m != axis.stroke_max_m) {
      const supervisor::SupervisorConfig stroked = with_stroke(sc, axis);
      const bool same = stroked.stroke_min_m == sc.stroke_min_m && stroked.stroke_max_m == sc.stroke_max_m &&
                        stroked.soft_min_m == sc.soft_min_m && stroked.soft_max_m == sc.soft_max_m;
      if (!same && supervisor_.configure(stroked)) sc = stroked;  // refused only while the valve is driven
    }
    // Kalman observer: the innovation monitor normalises by the design's
    // own innovation variance S (docs/supervisor.md, "Innovation"). Any
    // other design gets back the scale it had before a Kalman design
    // replaced it, unless the master has set one since.
    if (gains.innovation_var_m2 > 0.0) {
      const float kalman_sigma_m = static_cast<float>(
          supervisor::kalman_innovation_sigma_m(gains.innovation_var_m2, supervisor::kKalmanInnovationModelFloorM));
      if (!kalman_sigma_set_ || sc.innovation_sigma_m != kalman_sigma_m_) own_sigma_m_ = sc.innovation_sigma_m;
      sc.innovation_sigma_m = kalman_sigma_m;
      // Refused only while the valve is driven, where no configure() comes.
      if (supervisor_.configure(sc)) {
        kalman_sigma_set_ = true;
        kalman_sigma_m_ = kalman_sigma_m;
      }
    } else if (kalman_sigma_set_) {
      if (sc.innovation_sigma_m == kalman_sigma_m_) {
        sc.innovation_sigma_m = own_sigma_m_;
        supervisor_.configure(sc);
      }
      kalman_sigma_set_ = false;
    }
    set_mode_setpoint(cfg.setpoint_m);
    estimator_ = cfg.estimator;
    setpoint_m_ = cfg.setpoint_m;
    fault_ = Fault::kNone;
    trim_m_ = 0.0f;
    trim_t_ = T(0);
    return err;
  }

  // True when a's codes read from at most kSensorSpanSlackM past the
  // retracted end stop to at least that short of the extended one.
  static bool spans(const hal::AdcScale& a, const Axis& axis) {
    const double lo_m = static_cast<double>(a.offset_m) +
                        static_cast<double>(a.min_code) * static_cast<double>(a.metres_per_count);
    const double hi_m = static_cast<double>(a.offset_m) +
                        static_cast<double>(a.max_code) * static_cast<double>(a.metres_per_count);
    return lo_m <= static_cast<double>(axis.stroke_min_m) + kSensorSpanSlackM &&
           hi_m >= static_cast<double>(axis.stroke_max_m) - kSensorSpanSlackM;
  }

  // The tick body from its start timestamp t0; false on a faulted tick.
  bool run(std::uint32_t t0) {
    const hal::SensorSample s = backend_.read_sensors();
    const Fault f = fault_ != Fault::kNone ? fault_ : check(s);
    if (f != Fault::kNone) {
      hold_safe(f);
      return false;
    }
    measurement_ = measure(s);
    if (!drive_) {
      valve_code_ = dac_.zero_code;
      backend_.write_valve(valve_code_);
      backend_.set_valve_enabled(false);
      return finish(t0);
    }
    switch (mode_) {
      case Mode::kSetpoint:
        if (integral_on_) controller_.set_setpoint(trim(setpoint_m_));
        last_ = controller_.step(measurement_);
        break;
      case Mode::kProfiled: last_ = controller_.step(measurement_, generator_.step(measurement_.position_m)); break;
      case Mode::kStreamed: last_ = controller_.step(measurement_, streamed_ref()); break;
    }
    // The sign is exact (x 1 or x -1): with the default +1 no bit changes.
    valve_code_ = to_counts(valve_out(last_.valve_v));
    backend_.write_valve(valve_code_);
    backend_.set_valve_enabled(enable_allowed_);
    return finish(t0);
  }

  // The controller's command as the valve gets it: the direction
  // compensation (exact x 1 by default), the overlap compensation and the
  // null offset (skipped at their default 0, so no bit changes), then the
  // wiring sign (x 1 or x -1).
  T valve_out(T u_v) const {
    if constexpr (kFloat) {
      float v = u_v * (u_v > 0.0f ? axis_.valve_extend_scale : axis_.valve_retract_scale);
      if (axis_.valve_deadband_v != 0.0f) v += v > 0.0f ? axis_.valve_deadband_v : (v < 0.0f ? -axis_.valve_deadband_v : 0.0f);
      if (axis_.valve_null_offset_v != 0.0f) v += axis_.valve_null_offset_v;
      return axis_.valve_sign * v;
    } else {
      T v = u_v * (u_v > T(0) ? extend_t_ : retract_t_);
      if (deadband_on_) v = v + (v > T(0) ? deadband_t_ : (v < T(0) ? T(0) - deadband_t_ : T(0)));
      if (null_on_) v = v + null_t_;
      return sign_t_ * v;
    }
  }

  // Volts to DAC code, rounded half away from zero and clamped, in T:
  // hal::volts_to_counts for float; the same rule on T otherwise.
  std::int32_t to_counts(T u_v) const {
    if constexpr (kFloat) {
      return hal::volts_to_counts(u_v, dac_);
    } else {
      std::int64_t code = static_cast<std::int64_t>(dac_.zero_code) + round_int(u_v * counts_per_volt_t_);
      // (counts_per_volt_t_ holds counts_per_volt / 2^cpv_shift_: the
      // product stays inside the format; round_int scales it back.)
      if (code > dac_.max_code) code = dac_.max_code;
      if (code < dac_.min_code) code = dac_.min_code;
      return static_cast<std::int32_t>(code);
    }
  }
  std::int64_t round_int(T x) const {
    if constexpr (std::is_floating_point_v<T>) {
      return static_cast<std::int64_t>(x >= T(0) ? x + T(0.5) : x - T(0.5));
    } else {
      return x.round_scaled(cpv_shift_);
    }
  }

  // The sample in T: the converter's named scaling, in T arithmetic
  // (hal::counts_to_metres itself for float).
  core::Measurement<T> measure(const hal::SensorSample& s) const {
    if constexpr (kFloat) {
      return {hal::counts_to_metres(s.position_code, adc_), s.velocity_mps, s.accel_mps2};
    } else {
      const T y = offset_t_ + code_times_scale(s.position_code);
      // Rate sensors (measured estimator only) deliver float SI values.
      if (estimator_ != core::Estimator::kMeasured) return {y, T(0), T(0)};
      return {y, to_t(s.velocity_mps), to_t(s.accel_mps2)};
    }
  }

  // code x metres per count, exact in T (a code may exceed Fixed's
  // integer range; the product does not).
  T code_times_scale(std::int32_t code) const {
    if constexpr (std::is_floating_point_v<T>) return static_cast<T>(code) * metres_per_count_t_;
    else return metres_per_count_t_.times(code);
  }

  // float <-> T at the float interface (identity for float).
  // (For Fixed both are integer operations: fixed.h.)
  static constexpr T to_t(float x) { return core::scalar_from_float<T>(x); }
  static core::Reference<T> to_t(const core::Reference<float>& r) {
    if constexpr (kFloat) {
      return r;
    } else {
      return {to_t(r.position_m), to_t(r.velocity_mps), to_t(r.accel_mps2), to_t(r.jerk_mps3)};
    }
  }
  static constexpr float to_float(T x) { return core::scalar_to_float(x); }
  float position_float() const { return to_float(measurement_.position_m); }
  // The streamed reference in T (converted when it arrives, not per tick).
  const core::Reference<T>& streamed_ref() const {
    if constexpr (kFloat) return streamed_; else return streamed_t_;
  }

  // T copies of the float scalings the tick multiplies by (configure time).
  void set_scalings() {
    integral_on_ = axis_.integral_per_tick != 0.0f;
    deadband_on_ = axis_.valve_deadband_v != 0.0f;
    null_on_ = axis_.valve_null_offset_v != 0.0f;
    if constexpr (!kFloat) {
      metres_per_count_t_ = to_t(adc_.metres_per_count);
      offset_t_ = to_t(adc_.offset_m);
      // An ideal DAC's scaling (~2^28 counts/V) exceeds the format's range:
      // store it / 2^cpv_shift_ (exact, a power of two), below 1.
      if constexpr (std::is_floating_point_v<T>) {
        counts_per_volt_t_ = to_t(dac_.counts_per_volt);
      } else {
        cpv_shift_ = core::integer_bits_for(static_cast<double>(dac_.counts_per_volt));
        counts_per_volt_t_ = core::scalar_from<T>(static_cast<double>(dac_.counts_per_volt) / core::pow2(cpv_shift_));
      }
      sign_t_ = to_t(axis_.valve_sign);
      extend_t_ = to_t(axis_.valve_extend_scale);
      retract_t_ = to_t(axis_.valve_retract_scale);
      deadband_t_ = to_t(axis_.valve_deadband_v);
      null_t_ = to_t(axis_.valve_null_offset_v);
      integral_t_ = to_t(axis_.integral_per_tick);
      band_t_ = to_t(axis_.integral_band_m);
      limit_t_ = to_t(axis_.integral_limit_m);
    }
  }


  // The setpoint the controller gets in T: trimmed() for float; the same
  // rule in T otherwise.
  T trim(float r_m) {
    if constexpr (kFloat) {
      return trimmed(r_m);
    } else {
      const T r = to_t(r_m);
      if (!integral_on_) return r;
      const T e = r - measurement_.position_m;
      if (e < band_t_ && e > -band_t_) trim_t_ = trim_t_ + integral_t_ * e;
      if (trim_t_ > limit_t_) trim_t_ = limit_t_;
      if (trim_t_ < -limit_t_) trim_t_ = -limit_t_;
      return r + trim_t_;
    }
  }

  // The setpoint the controller gets: r itself, or r + the integral trim.
  float trimmed(float r_m) {
    if (axis_.integral_per_tick == 0.0f) return r_m;
    const float e = r_m - position_float();
    if (e < axis_.integral_band_m && e > -axis_.integral_band_m) trim_m_ += axis_.integral_per_tick * e;
    if (trim_m_ > axis_.integral_limit_m) trim_m_ = axis_.integral_limit_m;
    if (trim_m_ < -axis_.integral_limit_m) trim_m_ = -axis_.integral_limit_m;
    return r_m + trim_m_;
  }

  // A healthy tick's end: compute time, and the watchdog only when the
  // tick met its deadline.
  bool finish(std::uint32_t t0) {
    last_compute_stamps_ = backend_.timestamp() - t0;
    if (last_compute_stamps_ < period_stamps_) backend_.refresh_watchdog();
    return true;
  }

  // Back to the plain law on setpoint r_m: the generator rests there.
  void set_mode_setpoint(float r_m) {
    generator_.hold(r_m);
    streamed_ = {r_m, 0.0f, 0.0f, 0.0f};
    if constexpr (!kFloat) streamed_t_ = to_t(streamed_);
    mode_ = Mode::kSetpoint;
  }

  // Inside the axis's setpoint range (the stroke unless a parameter set
  // gave soft limits).
  bool in_stroke(float x) const { return core::in_range(x, axis_.setpoint_min_m, axis_.setpoint_max_m); }
  static bool finite(float x) { return core::in_range(x, -3.0e38f, 3.0e38f); }

  Fault check(const hal::SensorSample& s) const {
    if (!hal::code_valid(s.position_code, adc_)) return Fault::kPositionRange;
    if (estimator_ != core::Estimator::kMeasured) return Fault::kNone;
    if (!s.rates_valid) return Fault::kRatesMissing;
    if constexpr (kFloat) {
      if (!core::in_range(s.velocity_mps, -kMaxSensedVelocityMps, kMaxSensedVelocityMps) ||
          !core::in_range(s.accel_mps2, -kMaxSensedAccelMps2, kMaxSensedAccelMps2))
        return Fault::kRatesInvalid;
    } else if (!within(s.velocity_mps, kMaxSensedVelocityMps) || !within(s.accel_mps2, kMaxSensedAccelMps2)) {
      return Fault::kRatesInvalid;
    }
    return Fault::kNone;
  }

  // |x| <= m for a finite m > 0 from the bits alone (integer operations, no
  // FPU): the magnitudes order as their bits with the sign shifted out, and
  // NaN lies above infinity, so it fails as in_range() fails it.
  static constexpr bool within(float x, float m) {
    return (std::bit_cast<std::uint32_t>(x) << 1) <= (std::bit_cast<std::uint32_t>(m) << 1);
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
  core::Controller<T> controller_{core::ControllerConfig{}};
  // What the controller follows: its setpoint (the paper's law), the
  // generator's reference, or the last streamed reference.
  enum class Mode : std::uint8_t { kSetpoint, kProfiled, kStreamed };
  Mode mode_ = Mode::kSetpoint;
  motion::GeneratorT<T> generator_{};
  core::Reference<float> streamed_{};  // kStreamed: the reference; kSetpoint: the setpoint at rest
  core::Reference<T> streamed_t_{};    // T != float: streamed_ in T
  core::Estimator estimator_ = core::Estimator::kObserver;
  Fault fault_ = Fault::kNotConfigured;
  float setpoint_m_ = 0.0f;
  float trim_m_ = 0.0f;      // integral action's setpoint trim (Axis::integral_per_tick)
  bool drive_ = true;
  bool enable_allowed_ = true;
  core::Measurement<T> measurement_{};
  core::Command<T> last_{};
  bool integral_on_ = false;  // axis_.integral_per_tick != 0
  bool deadband_on_ = false;  // axis_.valve_deadband_v != 0 (T path)
  bool null_on_ = false;      // axis_.valve_null_offset_v != 0 (T path)
  T deadband_t_{}, null_t_{};  // T copies of the overlap compensation and null offset
  // T copies of the scalings (set_scalings(); unused for float).
  T metres_per_count_t_{}, offset_t_{}, counts_per_volt_t_{}, sign_t_{}, extend_t_{}, retract_t_{};
  int cpv_shift_ = 0;  // Fixed: counts_per_volt_t_ = counts_per_volt / 2^cpv_shift_
  T integral_t_{}, band_t_{}, limit_t_{}, trim_t_{};  // the integral trim in T (unused for float)
  std::int32_t valve_code_ = 0;
  std::uint32_t last_compute_stamps_ = 0;  // backend timestamp() units
  TimingRecorder timing_{period_stamps_};
  supervisor::Supervisor supervisor_{supervisor::default_config(),
                                     {adc_.metres_per_count, period_stamps_}};
  // The innovation scale a Kalman design wrote into the supervisor, and
  // the one it replaced (configure()).
  bool kalman_sigma_set_ = false;
  float kalman_sigma_m_ = 0.0f;
  float own_sigma_m_ = 0.0f;
  supervisor::TickInputs sup_in_{};  // the supervisor's inputs, updated in place each tick
  std::uint32_t ticks_ = 0;  // supervised ticks so far
  bool enabled_ = false;     // enable line as the supervised tick drove it
  Axis axis_{};              // soft limits, valve sign, sensor scaling (parameter set)
  ident::IdentExperiment* experiment_ = nullptr;  // set_experiment(): drives instead of the controller
  technician::ValveTest* valve_test_ = nullptr;   // set_valve_test(): drives instead of the controller
  bool experiment_drove_ = false;                 // the last driving tick was the experiment's
};

}  // namespace aquaservo::loop
