// The supervisor: the CiA 408 device state machine fed by the monitors.
// Pure: step(TickInputs) -> TickOutputs, fixed-size state, no HAL, no heap,
// no libm, no clock. One instance belongs to one loop.
#pragma once

#include <bit>
#include <cstdint>

#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/end_switch.h"
#include "aquaservo/supervisor/fault_code.h"
#include "aquaservo/supervisor/fault_history.h"
#include "aquaservo/supervisor/monitor_config.h"
#include "aquaservo/supervisor/monitors.h"
#include "aquaservo/supervisor/tick_io.h"

namespace aquaservo::supervisor {

/// Device state machine plus monitors. Single-context: step() runs in the
/// tick; configure(), history() and clear_history() from a context that
/// does not preempt it (the link handler between ticks).
class Supervisor {
 public:
  /// Starts in INIT with cfg, which must have passed validate().
  constexpr Supervisor(const SupervisorConfig& cfg, const Platform& p)
      : cfg_(cfg), monitors_(cfg, p) {}

  /// Replaces the monitor configuration. Refused (false) unless cfg
  /// validates and the valve is not driven (INIT, DISABLED, FAULT_DISABLED).
  constexpr bool configure(const SupervisorConfig& cfg) {
    if (validate(cfg).error != SupervisorConfigError::kOk) return false;
    if (drives_valve(state_) || state_ == DeviceState::kFaultReaction) return false;
    cfg_ = cfg;
    monitors_.configure(cfg);
    return true;
  }

  /// Takes the supervision observer's model of the design the loop runs
  /// (loop configure(), between ticks): the residual, frozen-sensor,
  /// following and valve-direction monitors derive their thresholds from it.
  constexpr void set_model(const PlantModel& m) { monitors_.set_model(m); }
  /// The model in use.
  constexpr const PlantModel& model() const { return monitors_.model(); }

  /// One tick: monitors, then transitions, then the output decision. A
  /// quiet tick (docs/supervisor.md, "Cost per tick": settled state, the
  /// same control word and setpoint, every monitor clean and at rest) is
  /// decided by Monitors::quiet()'s few compares and returns the previous
  /// decision; any other tick runs the full evaluation (full_step()). The
  /// reference stays valid until the next step().
  const TickOutputs& step(const TickInputs& in) {
    // Control word, "command received" and "setpoint received" in one
    // load (their bytes are adjacent, tick_io.h): the word must be the
    // quiet key's, and in ACTIVE a command must have come.
    const std::uint32_t w = master_bytes(in);
    if (in.end_switches == 0 &&  // a tripped switch is evaluated in full (end_switch.h)
        ((w ^ quiet_key_) & quiet_mask_) == 0 &&
        ((w & kSetpointReceivedBit) == 0 || std::bit_cast<std::uint32_t>(in.setpoint_m) == seen_setpoint_bits_) &&
        monitors_.quiet(in, out_.setpoint_m))
      return out_;
    return full_step(in);
  }

  /// The full evaluation of one tick, never the quiet path: the reference
  /// step() must agree with (tests compare the two on random ticks).
  const TickOutputs& step_full(const TickInputs& in) { return full_step(in); }

  /// Present state.
  constexpr DeviceState state() const { return state_; }
  /// The configuration in use (read-back).
  constexpr const SupervisorConfig& config() const { return cfg_; }
  /// The last 8 faults.
  constexpr const FaultHistory& history() const { return history_; }
  /// Clears the fault history: only on an explicit command.
  constexpr void clear_history() { history_.clear(); }
  /// Records the board's reset cause (a kReset* code) in the fault
  /// history: at boot, before the first tick, so it is the oldest entry.
  constexpr void record_reset(std::uint8_t code) {
    if (is_reset_code(code)) history_.push({static_cast<FaultCode>(code), 0, 0.0f});
  }

 private:
  constexpr void enter(DeviceState s, float y_m);
  const TickOutputs& full_step(const TickInputs& in);

  SupervisorConfig cfg_;
  Monitors monitors_;
  FaultHistory history_{};
  DeviceState state_ = DeviceState::kInit;
  Reaction reaction_ = Reaction::kDisable;  // of the fault being taken
  std::uint32_t latched_ = 0;               // fault bits taken since the last reset
  std::uint16_t prev_control_ = 0;
  float hold_m_ = 0.0f;                     // HOLD / FAULT_HOLD setpoint
  float active_m_ = 0.0f;                   // ACTIVE setpoint
  bool ack_ = false;                        // last setpoint received was accepted
  bool refused_ = false;                    // last setpoint received was outside the soft limits
  bool drove_ = false;                      // the previous tick drove the valve
  TickOutputs out_{};                       // the last decision (step() returns it)
  // Quiet ticks: master_bytes() of a tick that may reuse out_ under
  // quiet_mask_ (the control word; in ACTIVE also "command received";
  // "setpoint received" 0 when the last full step had no setpoint to
  // compare with; bit 31, which no tick has, while the last tick left
  // something pending), and the bits of the setpoint the last full step
  // processed.
  static constexpr std::uint32_t kCommandReceivedBit = 1u << 16;
  static constexpr std::uint32_t kSetpointReceivedBit = 1u << 24;
  static constexpr std::uint32_t kNeverQuietBit = 1u << 31;
  std::uint32_t quiet_key_ = kNeverQuietBit;
  std::uint32_t quiet_mask_ = kNeverQuietBit;
  std::uint32_t seen_setpoint_bits_ = 0;
};

/// True when, with the same control word and no monitor verdict, state s
/// would make no transition (a reset acts on an edge: a changed word).
constexpr bool settled(DeviceState s, DeviceState req) {
  switch (s) {
    case DeviceState::kActive: case DeviceState::kHold: case DeviceState::kDisabled: return s == req;
    case DeviceState::kFaultHold: return req != DeviceState::kDisabled;
    case DeviceState::kFaultDisabled: return true;
    default: return false;  // INIT waits for the configuration, FAULT_REACTION lasts one tick
  }
}

constexpr void Supervisor::enter(DeviceState s, float y_m) {
  if (s == DeviceState::kHold) hold_m_ = y_m;
  if (s == DeviceState::kActive) {
    active_m_ = y_m;  // starts from the present position: no jump
    ack_ = false;
  }
  state_ = s;
}

// Out of line: the quiet path of step() then needs no register saves.
[[gnu::noinline]] inline const TickOutputs& Supervisor::full_step(const TickInputs& in) {
  using S = DeviceState;
  const bool valid_y = in.position_input == PositionInput::kValid;
  const float y = valid_y ? in.position_m : hold_m_;
  const bool reset_edge = (in.control_word & ControlWord::kFaultReset) != 0 &&
                          (prev_control_ & ControlWord::kFaultReset) == 0;
  prev_control_ = in.control_word;
  const S req = requested_state(in.control_word);

  // Monitors run on the state this tick starts in.
  const Verdict v = with_end_switches(state_ == S::kInit ? Verdict{} : monitors_.evaluate(in, state_), in,
                                      drove_ && state_ != S::kInit, cfg_);
  TickOutputs& out = out_;
  out.fault_taken = FaultCode::kNone;

  if (state_ == S::kFaultReaction)  // one tick, then the reaction's fault state
    state_ = reaction_ == Reaction::kHold ? S::kFaultHold : S::kFaultDisabled;

  if (v.tripped_mask & ~latched_) {
    // A new fault: record it, take the worst reaction of what tripped.
    out.fault_taken = v.first_new(latched_);
    history_.push({out.fault_taken, in.tick, monitors_.value_of(out.fault_taken)});
    const bool disable = (v.disable_mask & ~latched_) != 0 || !drives_valve(state_) ||
                         state_ == S::kFaultDisabled;
    latched_ |= v.tripped_mask;
    if (state_ != S::kFaultHold || disable) {
      reaction_ = disable ? Reaction::kDisable : Reaction::kHold;
      if (reaction_ == Reaction::kHold && state_ != S::kFaultHold) hold_m_ = y;
      state_ = S::kFaultReaction;
    }
  } else {
    switch (state_) {
      case S::kInit:
        if (in.configured) enter(S::kDisabled, y);
        break;
      case S::kDisabled:
        if (req != S::kDisabled && valid_y) enter(S::kHold, y);
        break;
      case S::kHold:
        if (req == S::kDisabled) enter(S::kDisabled, y);
        else if (req == S::kActive) enter(S::kActive, y);
        break;
      case S::kActive:
        if (req != S::kActive) enter(req, y);
        break;
      case S::kFaultHold:
        if (req == S::kDisabled) {
          state_ = S::kFaultDisabled;
        } else if (reset_edge && v.cause_mask == 0 && req == S::kHold) {
          latched_ = 0;
          state_ = S::kHold;  // hold_m_ already holds the position captured at the fault
        }
        break;
      case S::kFaultDisabled:
        if (reset_edge && v.cause_mask == 0 && req == S::kDisabled) {
          latched_ = 0;
          state_ = S::kDisabled;
        }
        break;
      case S::kFaultReaction:
        break;
    }
  }

  if (in.setpoint_received) {
    const bool inside = within(in.setpoint_m, cfg_.soft_min_m, cfg_.soft_max_m);
    ack_ = inside && state_ == S::kActive;
    refused_ = !inside;
    if (ack_) active_m_ = in.setpoint_m;
  }
  seen_setpoint_bits_ = std::bit_cast<std::uint32_t>(in.setpoint_m);  // compared only if received

  out.state = state_;
  out.drive = drives_valve(state_) ||
              (state_ == S::kFaultReaction && reaction_ == Reaction::kHold);
  out.restart_estimator = out.drive && !drove_;
  drove_ = out.drive;
  out.setpoint_m = state_ == S::kActive ? active_m_ : (out.drive ? hold_m_ : y);
  out.cause_mask = v.cause_mask;
  std::uint16_t sw = state_bits(state_);
  if (v.cause_mask & latched_) sw |= StatusWord::kCausePresent;
  if (v.limit_touched || refused_) sw |= StatusWord::kLimitTouched;
  if (v.following_window) sw |= StatusWord::kFollowingError;
  if (ack_) sw |= StatusWord::kSetpointAck;
  out.status_word = sw;
  monitors_.commit(out.setpoint_m, in, out.drive);
  const bool quiet = settled(state_, req) && v.cause_mask == 0 && !v.limit_touched &&
                     !v.following_window && out.fault_taken == FaultCode::kNone &&
                     !out.restart_estimator && monitors_.at_rest();
  const bool link = state_ == S::kActive;  // the link monitor counts silent ticks
  quiet_key_ = quiet ? in.control_word | (link ? kCommandReceivedBit : 0u) : kNeverQuietBit;
  quiet_mask_ = quiet ? 0xFFFFu | (link ? 0xFF0000u : 0u) | (in.setpoint_received ? 0u : 0xFF000000u)
                      : kNeverQuietBit;
  return out;
}

}  // namespace aquaservo::supervisor
