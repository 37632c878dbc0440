// The monitors: each turns this tick's inputs into a violation, debounces
// it, and reports which faults are tripped. Pure, fixed-size state; the
// only divisions happen in configure(), never per tick.
#pragma once

#include <array>
#include <cstdint>

#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/fault_code.h"
#include "aquaservo/supervisor/monitor_config.h"
#include "aquaservo/supervisor/persistence.h"
#include "aquaservo/supervisor/tick_io.h"

namespace aquaservo::supervisor {

/// The control period in seconds, for the travel and tube integrations.
inline constexpr float kTickS = 0.001f;

/// Cap on one tick's normalised innovation z: a single wild sample trips the
/// CUSUM at any sane level, and an inf or NaN innovation counts as the cap.
inline constexpr float kInnovationCap = 1.0e6f;

/// What the monitors found this tick.
struct Verdict {
  std::uint32_t tripped_mask = 0;  ///< fault_bit() of faults whose debounce has tripped
  std::uint32_t disable_mask = 0;  ///< the tripped faults whose reaction is DISABLE
  std::uint32_t cause_mask = 0;    ///< faults violating this tick (cause present)
  bool limit_touched = false;      ///< at or beyond a soft stroke limit
  bool following_window = false;   ///< following error outside its window this tick
  std::array<float, kMaxFaultCode + 1> value{};  ///< monitored value, per fault code

  /// Lowest-numbered tripped fault not in latched (kNone if none).
  constexpr FaultCode first_new(std::uint32_t latched) const {
    const std::uint32_t m = tripped_mask & ~latched;
    for (std::uint8_t c = 1; c <= kMaxFaultCode; ++c)
      if (m & (std::uint32_t{1} << c)) return static_cast<FaultCode>(c);
    return FaultCode::kNone;
  }
  /// The value that tripped fault c.
  constexpr float value_of(FaultCode c) const { return value[static_cast<std::uint8_t>(c)]; }
};

/// The monitor bank with its debounce counters and integrator states.
class Monitors {
 public:
  /// cfg must have passed validate().
  constexpr Monitors(const SupervisorConfig& cfg, const Platform& p) : platform_(p) { configure(cfg); }

  /// Takes a new validated configuration; precomputes the per-tick limits.
  constexpr void configure(const SupervisorConfig& cfg) {
    cfg_ = cfg;
    const auto& m = cfg.monitors;
    inv_sigma2_ = 1.0f / (cfg.innovation_sigma_m * cfg.innovation_sigma_m);
    overrun_limit_ = static_cast<std::uint32_t>(
        m[idx(Monitor::kOverrun)].threshold * static_cast<float>(platform_.period_stamps));
    dac_tolerance_ = static_cast<std::int64_t>(m[idx(Monitor::kValveOutput)].threshold);
    tube_step_m_ = cfg.following_speed_mps * kTickS;
    noise_check_ = platform_.position_lsb_m > 0.0f && cfg.sensor_noise_m >= 2.0f * platform_.position_lsb_m;
    for (auto& c : counters_) c.clear();
    cusum_ = 0.0f;
    travel_m_ = 0.0f;
  }

  /// Evaluates every monitor that applies in state s.
  constexpr Verdict evaluate(const TickInputs& in, DeviceState s);

  /// Remembers this tick's outcome for the next: the setpoint followed, the
  /// position code, whether the valve was driven.
  constexpr void commit(float setpoint_m, const TickInputs& in, bool drive) {
    setpoint_m_ = setpoint_m;
    if (!drive) tube_m_ = in.position_m;
    last_code_ = in.position_code;
    have_code_ = in.position_input == PositionInput::kValid;
    drove_ = drive;
  }

 private:
  static constexpr std::size_t idx(Monitor m) { return static_cast<std::size_t>(m); }
  static constexpr std::size_t idx(FaultCode c) { return static_cast<std::size_t>(c); }

  // Debounces violation of fault c with its monitor's settings into v.
  constexpr void judge(Verdict& v, FaultCode c, bool violating, float value) {
    const MonitorConfig& mc = cfg_.monitors[idx(monitor_of(c))];
    if (!mc.enabled) return;
    const std::uint32_t bit = fault_bit(c);
    if (violating) v.cause_mask |= bit;
    v.value[idx(c)] = value;
    if (counters_[idx(c)].update(violating, mc.debounce_ticks)) {
      v.tripped_mask |= bit;
      if (mc.reaction == Reaction::kDisable) v.disable_mask |= bit;
    }
  }

  SupervisorConfig cfg_{};
  Platform platform_;
  std::array<Persistence, kMaxFaultCode + 1> counters_{};
  float inv_sigma2_ = 1.0f;
  std::uint32_t overrun_limit_ = 0;
  std::int64_t dac_tolerance_ = 0;
  float tube_step_m_ = 0.0f;
  bool noise_check_ = false;
  // Integrator states.
  float cusum_ = 0.0f;       // innovation CUSUM
  float travel_m_ = 0.0f;    // estimated travel since the code last changed
  float tube_m_ = 0.0f;      // following-error tube reference, moves toward the setpoint
  float setpoint_m_ = 0.0f;  // setpoint the loop followed last tick
  std::int32_t last_code_ = 0;
  bool have_code_ = false;
  bool drove_ = false;
  std::uint32_t link_silent_ = 0;  // ticks in ACTIVE without a valid command
};

constexpr Verdict Monitors::evaluate(const TickInputs& in, DeviceState s) {
  Verdict v{};
  const bool valid = in.position_input == PositionInput::kValid;
  const float y = in.position_m;

  // Position input: every state after INIT.
  for (FaultCode c : {FaultCode::kPositionRange, FaultCode::kPositionLiveZero,
                      FaultCode::kPositionSsiError, FaultCode::kRatesInvalid})
    judge(v, c, fault_code(in.position_input) == c, static_cast<float>(in.position_code));

  // Valve output read-back and timing: every state after INIT.
  std::int64_t diff = static_cast<std::int64_t>(in.dac_readback_code) - in.dac_written_code;
  if (diff < 0) diff = -diff;
  // |diff| <= 2^32 - 1: through uint32, the float conversion is one VFP
  // instruction on the target (no int64 library call on the tick path).
  judge(v, FaultCode::kDacReadback, diff > dac_tolerance_,
        static_cast<float>(static_cast<std::uint32_t>(diff)));
  judge(v, FaultCode::kEnableReadback, in.enable_readback != in.enable_written,
        in.enable_readback ? 1.0f : 0.0f);
  judge(v, FaultCode::kOverrun, in.compute_stamps > overrun_limit_,
        static_cast<float>(in.compute_stamps));
  judge(v, FaultCode::kMissedTicks,
        static_cast<float>(in.missed_in_row) >= cfg_.monitors[idx(Monitor::kMissedTicks)].threshold,
        static_cast<float>(in.missed_in_row));

  // Motion monitors: only while the loop drove the valve last tick and the
  // sample is usable; their counters restart whenever they do not apply.
  if (drove_ && valid) {
    // Frozen sensor: the code has not changed while the estimate travelled,
    // or (with a noisy sensor) has not changed at all.
    const bool same = have_code_ && in.position_code == last_code_;
    const float speed = in.velocity_est_mps < 0.0f ? -in.velocity_est_mps : in.velocity_est_mps;
    travel_m_ = same ? travel_m_ + speed * kTickS : 0.0f;
    judge(v, FaultCode::kSensorFrozen,
          same && (noise_check_ || travel_m_ > cfg_.monitors[idx(Monitor::kFrozenSensor)].threshold),
          travel_m_);

    // Innovation: CUSUM of the normalised innovation squared.
    if (in.innovation_valid) {
      float z = in.innovation_m * in.innovation_m * inv_sigma2_;
      if (!(z < kInnovationCap)) z = kInnovationCap;
      cusum_ += z - cfg_.innovation_drift;
      if (cusum_ < 0.0f) cusum_ = 0.0f;
      judge(v, FaultCode::kInnovation, cusum_ > cfg_.monitors[idx(Monitor::kInnovation)].threshold,
            cusum_);
    }

    // Following error: y must lie within the window of the segment between
    // the tube reference (moving toward r at the slowest speed the loop is
    // allowed) and r itself.
    // The reference ratchets to the best progress so far: it never lags
    // behind a position already reached, so a jam in mid-travel is seen
    // after window / speed, not after the slow reference catches up.
    const float r = setpoint_m_;
    if (tube_m_ < r) {
      if (y > tube_m_) tube_m_ = y < r ? y : r;
      tube_m_ = (tube_m_ + tube_step_m_ < r) ? tube_m_ + tube_step_m_ : r;
    } else if (tube_m_ > r) {
      if (y < tube_m_) tube_m_ = y > r ? y : r;
      tube_m_ = (tube_m_ - tube_step_m_ > r) ? tube_m_ - tube_step_m_ : r;
    }
    const float lo = tube_m_ < r ? tube_m_ : r;
    const float hi = tube_m_ < r ? r : tube_m_;
    const float dev = y < lo ? lo - y : (y > hi ? y - hi : 0.0f);
    v.following_window = dev > cfg_.monitors[idx(Monitor::kFollowingError)].threshold;
    judge(v, FaultCode::kFollowingError, v.following_window, dev);

    // Stroke: beyond a soft limit by more than the tolerance.
    const float tol = cfg_.monitors[idx(Monitor::kStrokeLimit)].threshold;
    v.limit_touched = y <= cfg_.soft_min_m || y >= cfg_.soft_max_m;
    judge(v, FaultCode::kStrokeLimit, y < cfg_.soft_min_m - tol || y > cfg_.soft_max_m + tol, y);
  } else {
    for (FaultCode c : {FaultCode::kSensorFrozen, FaultCode::kInnovation,
                        FaultCode::kFollowingError, FaultCode::kStrokeLimit})
      counters_[idx(c)].clear();
    travel_m_ = 0.0f;
    cusum_ = 0.0f;
  }

  // Link: only in ACTIVE; any valid command restarts the count.
  if (s == DeviceState::kActive) {
    link_silent_ = in.command_received ? 0 : link_silent_ + 1;
    const MonitorConfig& mc = cfg_.monitors[idx(Monitor::kLinkTimeout)];
    if (mc.enabled && link_silent_ >= mc.debounce_ticks) {
      v.cause_mask |= fault_bit(FaultCode::kLinkTimeout);
      v.tripped_mask |= fault_bit(FaultCode::kLinkTimeout);
      if (mc.reaction == Reaction::kDisable) v.disable_mask |= fault_bit(FaultCode::kLinkTimeout);
      v.value[idx(FaultCode::kLinkTimeout)] = static_cast<float>(link_silent_);
    }
  } else {
    link_silent_ = 0;
  }
  return v;
}

}  // namespace aquaservo::supervisor
