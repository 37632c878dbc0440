// The monitors: each turns this tick's inputs into a violation, debounces
// it, and reports which faults are tripped. Pure, fixed-size state; the
// only divisions happen in configure(), never per tick.
#pragma once

#include <array>
#include <cstdint>

#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/fault_code.h"
#include "aquaservo/supervisor/monitor_config.h"
#include "aquaservo/supervisor/motion_model.h"
#include "aquaservo/supervisor/persistence.h"
#include "aquaservo/supervisor/tick_io.h"

namespace aquaservo::supervisor {

/// The control period in seconds, for the travel and tube integrations.
inline constexpr float kTickS = 0.001f;

/// Model floor of the residual test, metres, added to the noise floor:
/// what the supervision observer's float arithmetic, the DAC's quantisation
/// and the plant's unmodelled nonlinearity leave in a fault-free residual
/// (docs/supervisor.md, "Supervision observer").
inline constexpr float kResidualFloorM = 25.0e-6f;

/// Valve-direction monitor: the supervision observer's velocity counts once
/// it has kept one sign at kDirectionMinV x Kqa or more for
/// kDirectionRunTicks ticks in a row. 1 V moves a nominal piston 10 um per
/// tick, the sensor noise's size (10 um at most); the model's velocity
/// already carries the valve and column lag, so 3 ticks suffice (the
/// command itself needed 6, 1/wn = 5.6 ms; docs/supervisor.md).
inline constexpr float kDirectionMinV = 1.0f;
inline constexpr std::int32_t kDirectionRunTicks = 3;

/// The run after one more command of |u| >= kDirectionMinV: one longer if
/// the sign (up: positive) is the run's, else a new run of 1; the count is
/// signed as the command and capped at kDirectionRunTicks.
constexpr std::int32_t next_run(std::int32_t run, bool up) {
  if (up) return run > 0 ? (run < kDirectionRunTicks ? run + 1 : run) : 1;
  return run < 0 ? (run > -kDirectionRunTicks ? run - 1 : run) : -1;
}

/// Square root from below for configure time (Newton, no libm): x >= 0.
constexpr float sqrt_below(float x) {
  if (!(x > 0.0f)) return 0.0f;
  float r = x > 1.0f ? x : 1.0f;
  for (int i = 0; i < 64; ++i) r = 0.5f * (r + x / r);
  while (r * r > x) r *= (1.0f - 1e-6f);
  return r;
}

/// What the monitors found this tick: bit masks of fault_bit() codes.
struct Verdict {
  std::uint32_t tripped_mask = 0;  ///< faults whose debounce has tripped
  std::uint32_t disable_mask = 0;  ///< the tripped faults whose reaction is DISABLE
  std::uint32_t cause_mask = 0;    ///< faults violating this tick (cause present)
  bool limit_touched = false;      ///< at or beyond a soft stroke limit
  bool following_window = false;   ///< following error outside its window this tick

  /// Lowest-numbered tripped fault not in latched (kNone if none).
  constexpr FaultCode first_new(std::uint32_t latched) const {
    const std::uint32_t m = tripped_mask & ~latched;
    return m == 0 ? FaultCode::kNone : static_cast<FaultCode>(__builtin_ctz(m));
  }
};

/// The monitor bank with its debounce counters and integrator states.
/// Cost: a fault-free tick evaluates each monitor's comparison into one
/// violation mask and touches no counter (all are 0); counters, values and
/// masks are updated only for monitors that violate or have not yet decayed.
class Monitors {
 public:
  /// cfg must have passed validate().
  constexpr Monitors(const SupervisorConfig& cfg, const Platform& p) : platform_(p) { configure(cfg); }

  /// Takes a new validated configuration; precomputes the per-tick limits
  /// and per-fault debounce tops and reaction masks.
  constexpr void configure(const SupervisorConfig& cfg) {
    cfg_ = cfg;
    const auto& m = cfg.monitors;
    overrun_limit_ = static_cast<std::uint32_t>(
        m[idx(Monitor::kOverrun)].threshold * static_cast<float>(platform_.period_stamps));
    dac_tolerance_ = static_cast<std::int64_t>(m[idx(Monitor::kValveOutput)].threshold);
    missed_limit_ = static_cast<std::uint32_t>(m[idx(Monitor::kMissedTicks)].threshold);
    // A code may stay unchanged while the piston moves less than one
    // resolution step: the frozen travel allows 1.5 LSB beyond its threshold.
    frozen_m_ = m[idx(Monitor::kFrozenSensor)].threshold + 1.5f * platform_.position_lsb_m;
    residual_floor_m_ = residual_floor_m(cfg);
    window_m_ = m[idx(Monitor::kFollowingError)].threshold;
    direction_h_m_ = m[idx(Monitor::kValveDirection)].threshold;
    stroke_lo_m_ = cfg.soft_min_m - m[idx(Monitor::kStrokeLimit)].threshold;
    stroke_hi_m_ = cfg.soft_max_m + m[idx(Monitor::kStrokeLimit)].threshold;
    tube_step_m_ = cfg.following_speed_mps * kTickS;
    // Compute times below 2^overrun_shift_ are below the overrun limit.
    overrun_shift_ = 0;
    while (overrun_shift_ < 31 && (std::uint64_t{2} << overrun_shift_) - 1u <= overrun_limit_) ++overrun_shift_;
    enabled_mask_ = 0;
    disable_cfg_mask_ = 0;
    for (std::uint8_t c = 1; c <= kMaxFaultCode; ++c) {
      const MonitorConfig& mc = m[idx(monitor_of(static_cast<FaultCode>(c)))];
      top_[c] = static_cast<std::uint16_t>(2u * mc.debounce_ticks);
      if (mc.enabled) enabled_mask_ |= std::uint32_t{1} << c;
      if (mc.reaction == Reaction::kDisable) disable_cfg_mask_ |= std::uint32_t{1} << c;
    }
    link_top_ = m[idx(Monitor::kLinkTimeout)].debounce_ticks;
    for (auto& c : counters_) c.clear();
    live_mask_ = 0;
    tripped_ = 0;
    travel_m_ = 0.0f;
    direction_run_ = 0;
    direction_m_ = 0.0f;
  }

  /// Takes the model of the design the loop runs (the loop's configure());
  /// the residual's noise floor and the tube rate follow from it.
  constexpr void set_model(const PlantModel& model) {
    model_ = model;
    residual_floor_m_ = residual_floor_m(cfg_);
  }

  /// The model in use.
  constexpr const PlantModel& model() const { return model_; }

  /// Evaluates every monitor that applies in state s.
  constexpr Verdict evaluate(const TickInputs& in, DeviceState s);

  /// The quiet tick: true when every monitor is clean this tick and would
  /// stay at rest, having done what evaluate() and commit() do on such a
  /// tick (where an undriven axis is); false, with nothing changed, when
  /// evaluate() must run. Only valid after at_rest() held at the end of the
  /// previous tick. A driven tick is never quiet: the supervision observer
  /// steps on every one (issue 16), which is evaluate()'s work.
  constexpr bool quiet(const TickInputs& in, float& undriven_setpoint_m) {
    // The digital checks folded into one word, one branch for all: a
    // read-back mismatch, an unusable sample, a profiled move, any missed
    // tick (the limit is >= 1), a compute time of 2^overrun_shift_ or more
    // (<= the overrun limit).
    const std::uint32_t odd =
        static_cast<std::uint32_t>(in.dac_readback_code ^ in.dac_written_code) |
        static_cast<std::uint32_t>(in.enable_readback ^ in.enable_written) |
        static_cast<std::uint32_t>(in.position_input) | static_cast<std::uint32_t>(in.move_running) |
        in.missed_in_row | (in.compute_stamps >> overrun_shift_);
    if (odd != 0 || drove_) return false;
    // Motion monitors off: only remember where the axis is.
    const float y = in.position_m;
    setpoint_m_ = y;
    tube_m_ = y;
    last_code_ = in.position_code;
    direction_run_ = 0;
    motion_.coast(model_, y);
    undriven_setpoint_m = y;  // the supervisor's setpoint of an undriven axis
    return true;
  }

  /// True when nothing is pending for the next tick: no counter above 0,
  /// no fault tripped, the direction CUSUM and the link count at 0, the
  /// direction run short of the CUSUM, the code known, and the valve not
  /// driven (a driven tick steps the supervision observer).
  constexpr bool at_rest() const {
    return (live_mask_ | tripped_ | link_silent_) == 0 && direction_run_ < kDirectionRunTicks - 1 &&
           direction_run_ > 1 - kDirectionRunTicks &&
           direction_m_ == 0.0f && have_code_ && !drove_;
  }

  /// The monitored value at the last violating tick of fault c, in the
  /// monitor's unit (what the fault history records).
  constexpr float value_of(FaultCode c) const { return value_[static_cast<std::size_t>(c)]; }

  /// Remembers this tick's outcome for the next: the setpoint followed, the
  /// position code, whether the valve was driven.
  constexpr void commit(float setpoint_m, const TickInputs& in, bool drive) {
    setpoint_m_ = setpoint_m;
    if (!drive) tube_m_ = in.position_m;
    // The supervision observer starts where the axis is on every tick that
    // was not driven before (the valve was closed), its column ringing
    // down meanwhile.
    if (!drive || !drove_) motion_.coast(model_, in.position_m);
    last_code_ = in.position_code;
    have_code_ = in.position_input == PositionInput::kValid;
    drove_ = drive;
    y_prev_m_ = in.position_m;
  }

 private:
  static constexpr std::size_t idx(Monitor m) { return static_cast<std::size_t>(m); }

  // Residual noise floor: the innovation monitor's threshold x the noise
  // std dev (the declared sensor noise or the Kalman design's, whichever is
  // larger, with the quantisation's LSB / sqrt(12)) plus the model floor.
  constexpr float residual_floor_m(const SupervisorConfig& cfg) const {
    const float noise_m = cfg.sensor_noise_m > model_.design_noise_m ? cfg.sensor_noise_m : model_.design_noise_m;
    const float lsb_m = platform_.position_lsb_m;
    return cfg.monitors[idx(Monitor::kInnovation)].threshold *
               sqrt_below(noise_m * noise_m + lsb_m * lsb_m / 12.0f) + kResidualFloorM;
  }
  static constexpr std::uint32_t bit(FaultCode c) { return fault_bit(c); }

  // Motion-monitor bits: their counters restart whenever they do not apply.
  static constexpr std::uint32_t kMotionMask =
      fault_bit(FaultCode::kSensorFrozen) | fault_bit(FaultCode::kInnovation) |
      fault_bit(FaultCode::kFollowingError) | fault_bit(FaultCode::kStrokeLimit) |
      fault_bit(FaultCode::kValveDirection);

  SupervisorConfig cfg_{};
  Platform platform_;
  std::array<Persistence, kMaxFaultCode + 1> counters_{};
  std::array<std::uint16_t, kMaxFaultCode + 1> top_{};
  std::array<float, kMaxFaultCode + 1> value_{};
  std::uint32_t enabled_mask_ = 0;      // monitors switched on
  std::uint32_t disable_cfg_mask_ = 0;  // faults whose reaction is DISABLE
  std::uint32_t live_mask_ = 0;         // counters above 0
  std::uint32_t tripped_ = 0;           // counters at their top
  std::uint16_t link_top_ = 0;
  std::uint32_t overrun_limit_ = 0;
  std::int64_t dac_tolerance_ = 0;
  std::uint32_t missed_limit_ = 0;
  float frozen_m_ = 0.0f;
  float residual_floor_m_ = 0.0f;  // noise floor of the residual test, metres
  float window_m_ = 0.0f;
  float stroke_lo_m_ = 0.0f;
  float stroke_hi_m_ = 0.0f;
  float tube_step_m_ = 0.0f;
  float direction_h_m_ = 0.0f;
  PlantModel model_{};   // the design's model (set_model())
  MotionModel motion_{};  // the supervision observer's state
  std::uint32_t overrun_shift_ = 0;  // quiet(): compute >> shift == 0 is no overrun
  // Integrator states.
  float travel_m_ = 0.0f;    // the model's travel since the code last changed (signed)
  float tube_m_ = 0.0f;      // following-error tube reference, moves toward the setpoint
  float setpoint_m_ = 0.0f;  // setpoint the loop followed last tick
  std::int32_t last_code_ = 0;
  bool have_code_ = false;
  bool drove_ = false;
  std::uint32_t link_silent_ = 0;  // ticks in ACTIVE without a valid command
  std::int32_t direction_run_ = 0;   // ticks the command kept one sign at >= kDirectionMinV, signed as
                                     // the command (capped at +-kDirectionRunTicks); 0: no run
  float direction_m_ = 0.0f;         // CUSUM of the travel against the command, metres
  float y_prev_m_ = 0.0f;            // position of the previous tick (full evaluations only)
};

constexpr Verdict Monitors::evaluate(const TickInputs& in, DeviceState s) {
  Verdict v{};
  std::uint32_t viol = 0;
  const bool valid = in.position_input == PositionInput::kValid;
  const float y = in.position_m;

  // Position input: every state after INIT.
  if (!valid) {
    const FaultCode c = fault_code(in.position_input);
    viol |= bit(c);
    value_[static_cast<std::size_t>(c)] = static_cast<float>(in.position_code);
  }
  // Valve output read-back and timing: every state after INIT.
  if (in.dac_readback_code != in.dac_written_code) {
    std::int64_t diff = static_cast<std::int64_t>(in.dac_readback_code) - in.dac_written_code;
    if (diff < 0) diff = -diff;
    if (diff > dac_tolerance_) {
      viol |= bit(FaultCode::kDacReadback);
      // |diff| <= 2^32 - 1: through uint32, the float conversion is one VFP
      // instruction on the target (no int64 library call on the tick path).
      value_[static_cast<std::size_t>(FaultCode::kDacReadback)] =
          static_cast<float>(static_cast<std::uint32_t>(diff));
    }
  }
  if (in.enable_readback != in.enable_written) {
    viol |= bit(FaultCode::kEnableReadback);
    value_[static_cast<std::size_t>(FaultCode::kEnableReadback)] = in.enable_readback ? 1.0f : 0.0f;
  }
  if (in.compute_stamps > overrun_limit_) {
    viol |= bit(FaultCode::kOverrun);
    value_[static_cast<std::size_t>(FaultCode::kOverrun)] = static_cast<float>(in.compute_stamps);
  }
  if (in.missed_in_row >= missed_limit_) {
    viol |= bit(FaultCode::kMissedTicks);
    value_[static_cast<std::size_t>(FaultCode::kMissedTicks)] = static_cast<float>(in.missed_in_row);
  }

  // Motion monitors: only while the loop drove the valve last tick and the
  // sample is usable.
  if (drove_ && valid) {
    // The supervision observer: what last tick's command must have done.
    const ModelTick mt = model_.valid ? motion_.step(model_, in.valve_v, y) : ModelTick{y, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, y, 0.0f, 0.0f};
    motion_.keep(mt);

    // Frozen sensor: the code has not changed while the model, driven by
    // the command alone, travelled more than the threshold (whatever the
    // estimator believes: an observer trusting the frozen reading pulls
    // its own speed to zero).
    if (have_code_ && in.position_code == last_code_) {
      travel_m_ += mt.travel_m;
      if (__builtin_fabsf(travel_m_) > frozen_m_) {
        viol |= bit(FaultCode::kSensorFrozen);
        value_[static_cast<std::size_t>(FaultCode::kSensorFrozen)] = travel_m_;
      }
    } else {
      travel_m_ = 0.0f;
    }

    // Residual (fault code "innovation"): the reading against the model,
    // beyond the model-error bound and the noise floor, in either channel
    // (slow: jams and stuck valves, whose residual grows with the command;
    // fast: offsets, which jump it at once, also during fast moves).
    if (model_.valid && (!(__builtin_fabsf(mt.residual_m) <= mt.bound_m + residual_floor_m_) ||
                         !(__builtin_fabsf(mt.fast_residual_m) <= mt.fast_bound_m + residual_floor_m_))) {
      viol |= bit(FaultCode::kInnovation);
      value_[static_cast<std::size_t>(FaultCode::kInnovation)] = mt.residual_m;
    }

    // Following error: y must lie within the window of the segment between
    // the tube reference and r itself. The tube moves toward r as a loop
    // slower than this one would (a fraction of the slowest closed-loop
    // mode of the design and Kp, model.follow_rate_per_tick; at most at
    // following_speed_mps) and lands on r once within half the window. It
    // ratchets to the best progress so far: it never lags behind a
    // position already reached, so a jam in mid-travel is seen. During a
    // profiled move r is the profile's reference r(t): running ahead of
    // it by more than the window trips too.
    const float r = in.move_running ? in.move_reference_m : setpoint_m_;
    float lo = r, hi = r;
    if (tube_m_ != r) {
      const bool below = tube_m_ < r;
      if (below ? y > tube_m_ : y < tube_m_) tube_m_ = below ? (y < r ? y : r) : (y > r ? y : r);
      const float gap = below ? r - tube_m_ : tube_m_ - r;
      float step = model_.follow_rate_per_tick > 0.0f ? model_.follow_rate_per_tick * gap : tube_step_m_;
      if (step > tube_step_m_) step = tube_step_m_;
      if (gap <= 0.5f * window_m_ || step >= gap) {
        tube_m_ = r;
      } else {
        tube_m_ = below ? tube_m_ + step : tube_m_ - step;
        (below ? lo : hi) = tube_m_;
      }
    }
    const float dev = y < lo ? lo - y : (y > hi ? y - hi : 0.0f);
    if (dev > window_m_) {
      v.following_window = true;
      viol |= bit(FaultCode::kFollowingError);
      value_[static_cast<std::size_t>(FaultCode::kFollowingError)] = dev;
    }

    // Valve direction: once the model's velocity (the command through the
    // valve and column lag, whatever the estimator) has kept one sign at
    // kDirectionMinV x Kqa or more for kDirectionRunTicks ticks, the
    // piston moves that way; the CUSUM adds up the travel against it
    // (noise adds and cancels: its sum telescopes) and trips past the
    // threshold. A reversed valve turns the loop into positive feedback
    // and the piston runs away from the command at once. Without a model:
    // the command itself.
    {
      const float w = model_.valid ? mt.v_mps : in.valve_v;
      const float w_min = model_.valid ? kDirectionMinV * model_.speed_per_v : kDirectionMinV;
      const bool up = w > 0.0f;
      direction_run_ = __builtin_fabsf(w) >= w_min ? next_run(direction_run_, up) : 0;
      if (direction_run_ == kDirectionRunTicks || direction_run_ == -kDirectionRunTicks) {
        const float dy = y - y_prev_m_;
        direction_m_ += up ? -dy : dy;
        if (direction_m_ < 0.0f) direction_m_ = 0.0f;
        if (direction_m_ > direction_h_m_) {
          viol |= bit(FaultCode::kValveDirection);
          value_[static_cast<std::size_t>(FaultCode::kValveDirection)] = direction_m_;
        }
      } else {
        direction_m_ = 0.0f;
      }
    }

    // Stroke: beyond a soft limit by more than the tolerance.
    v.limit_touched = y <= cfg_.soft_min_m || y >= cfg_.soft_max_m;
    if (y < stroke_lo_m_ || y > stroke_hi_m_) {
      viol |= bit(FaultCode::kStrokeLimit);
      value_[static_cast<std::size_t>(FaultCode::kStrokeLimit)] = y;
    }
  } else if ((live_mask_ & kMotionMask) != 0 || travel_m_ != 0.0f || direction_run_ != 0) {
    for (FaultCode c : {FaultCode::kSensorFrozen, FaultCode::kInnovation, FaultCode::kFollowingError,
                        FaultCode::kStrokeLimit, FaultCode::kValveDirection})
      counters_[static_cast<std::size_t>(c)].clear();
    live_mask_ &= ~kMotionMask;
    tripped_ &= ~kMotionMask;
    travel_m_ = 0.0f;
    direction_run_ = 0;
    direction_m_ = 0.0f;
  }

  // Debounce: only counters that violate or have not decayed yet.
  viol &= enabled_mask_;
  std::uint32_t active = (viol | live_mask_) & ~bit(FaultCode::kLinkTimeout);
  while (active != 0) {
    const int c = __builtin_ctz(active);
    active &= active - 1;
    const std::uint32_t b = std::uint32_t{1} << c;
    Persistence& p = counters_[static_cast<std::size_t>(c)];
    const bool trip = p.update((viol & b) != 0, static_cast<std::uint16_t>(top_[static_cast<std::size_t>(c)] / 2));
    live_mask_ = p.count != 0 ? (live_mask_ | b) : (live_mask_ & ~b);
    tripped_ = trip ? (tripped_ | b) : (tripped_ & ~b);
  }

  // Link: only in ACTIVE; any valid command restarts the count.
  if (s == DeviceState::kActive) {
    link_silent_ = in.command_received ? 0 : link_silent_ + 1;
    if ((enabled_mask_ & bit(FaultCode::kLinkTimeout)) != 0 && link_silent_ >= link_top_) {
      viol |= bit(FaultCode::kLinkTimeout);
      tripped_ |= bit(FaultCode::kLinkTimeout);
      value_[static_cast<std::size_t>(FaultCode::kLinkTimeout)] = static_cast<float>(link_silent_);
    } else {
      tripped_ &= ~bit(FaultCode::kLinkTimeout);
    }
  } else {
    link_silent_ = 0;
    tripped_ &= ~bit(FaultCode::kLinkTimeout);
  }

  v.cause_mask = viol;
  v.tripped_mask = tripped_;
  v.disable_mask = tripped_ & disable_cfg_mask_;
  return v;
}

}  // namespace aquaservo::supervisor
