// The board's side of the identification experiment (firmware/ident): the
// link's start / abort / get requests (protocol/ident_codec.h) and the
// experiment's course through the supervised ticks.
//
// Course. A start is accepted only in DISABLED (valve not driven, no drive
// request pending) with settings that pass ident::check_start; it arms the
// experiment. It runs from the first tick the master requests ACTIVE: the
// supervisor goes DISABLED -> HOLD -> ACTIVE as for any drive, and while
// it drives in HOLD or ACTIVE the loop writes the experiment's command
// instead of the controller's (ControlLoop::set_experiment). Every monitor
// the supervisor runs stays active (position input, stroke limits, valve
// and enable read-back, overrun, missed ticks, link timeout, the frozen
// sensor's noise check) except two that judge a controller, not an open
// experiment: following error (the experiment is meant to wander) and
// innovation (no observer runs); they are switched off at the start and
// restored once the valve is no longer driven. It ends
//   - by itself (duration elapsed, or the position left its stop window):
//     valve command 0 V on that tick, DISABLED from the next;
//   - by an abort request, or the master lowering its request below ACTIVE
//     (a lost link in link mode lowers it too): DISABLED from the next tick;
//   - by a monitor: the supervisor's configured reaction (FAULT_DISABLED, or
//     FAULT_HOLD where the controller, re-primed, holds the position).
// After an end by itself or an abort the request stays lowered until the
// master's own request is DISABLED: nothing re-enables on its own.
//
// Main context: handle() and restore() with the tick masked. Tick context:
// before_tick() and after_tick() around the loop's supervised tick.
#pragma once

#include <cstdint>

#include "aquaservo/app/monitor_lease.h"
#include "aquaservo/app/step_scalar.h"

#include "aquaservo/ident/experiment.h"
#include "aquaservo/ident/start_check.h"
#include "aquaservo/loop/supervisor_io.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/device_messages.h"
#include "aquaservo/protocol/ident_codec.h"
#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/supervisor.h"

namespace aquaservo::app {

/// Identification experiment service for one loop (a loop::ControlLoop).
/// Not interrupt-safe: see the header comment for which call runs where.
template <class Loop>
class IdentService {
 public:
  using Phase = protocol::IdentPhase;

  /// True when type is a request of the identification group.
  static constexpr bool handles(std::uint8_t type) {
    return type == std::uint8_t(protocol::ident_msg::kStart) ||
           type == std::uint8_t(protocol::ident_msg::kAbort) ||
           type == std::uint8_t(protocol::ident_msg::kGet);
  }

  /// Answers one request of the group. may_start: the application allows
  /// a drive from here (supervised ticks, no drive request pending, link
  /// not lost). Main context, tick masked.
  protocol::Wire handle(const protocol::Frame& f, Loop& loop, bool may_start) {
    using protocol::Status;
    if (f.type == std::uint8_t(protocol::ident_msg::kGet)) {
      if (f.length != 0) return status(f.type, Status::kBadFrame, 0);
      return protocol::encode(protocol::IdentReply{phase_, experiment_.ticks(), duration_ticks_, fault_});
    }
    if (f.type == std::uint8_t(protocol::ident_msg::kAbort)) {
      if (f.length != 0) return status(f.type, Status::kBadFrame, 0);
      if (busy()) {
        stop(Phase::kAborted, loop);
        lowered_ = true;
      }
      return status(f.type, Status::kOk, 0);
    }
    protocol::IdentStart s{};
    if (!protocol::decode(f, s)) return status(f.type, Status::kBadFrame, 0);
    if (busy()) return status(f.type, Status::kBusy, static_cast<std::uint8_t>(phase_));
    const supervisor::DeviceState st = loop.supervisor().state();
    if (!may_start || st != supervisor::DeviceState::kDisabled)
      return status(f.type, protocol::kBadState, static_cast<std::uint8_t>(st));
    const supervisor::SupervisorConfig& cfg = loop.supervisor().config();
    const ident::IdentError e =
        ident::check_start(s.config, cfg.soft_min_m, cfg.soft_max_m, as_float(loop.last_measurement().position_m));
    if (e != ident::IdentError::kOk)
      return status(f.type, Status::kBadValue, static_cast<std::uint8_t>(e));
    restore(loop);  // a previous run's monitors, if no poll restored them yet
    saved_ = cfg;
    if (!loop.supervisor().configure(with_controller_monitors(cfg, false, false)))
      return status(f.type, protocol::kBadState, static_cast<std::uint8_t>(st));
    restore_pending_ = true;
    experiment_ = ident::IdentExperiment(s.config);
    loop.set_experiment(&experiment_);
    duration_ticks_ = s.config.duration_ticks;
    fault_ = 0;
    lowered_ = false;
    phase_ = Phase::kArmed;
    return status(f.type, Status::kOk, 0);
  }

  /// The master's inputs as the coming tick's supervisor is to see them:
  /// a request below ACTIVE ends a running experiment (HOLD: the request
  /// is lowered to DISABLED), and after an end the request stays lowered
  /// until the master's is DISABLED. Tick context.
  loop::MasterInputs before_tick(const loop::MasterInputs& m, Loop& loop) {
    using S = supervisor::DeviceState;
    const S req = supervisor::requested_state(m.control_word);
    if ((phase_ == Phase::kRunning && req != S::kActive) || (phase_ == Phase::kArmed && req == S::kHold)) {
      stop(Phase::kAborted, loop);
      lowered_ = true;
    }
    if (lowered_ && req == S::kDisabled) lowered_ = false;  // handed back to the master
    loop::MasterInputs e = m;
    if (lowered_) e.control_word = supervisor::ControlWord::kRequestDisabled;
    return e;
  }

  /// Follows the experiment through the tick the loop just ran. Tick context.
  void after_tick(const supervisor::TickOutputs& out, Loop& loop) {
    if (busy()) {
      if (supervisor::is_fault(out.state)) {
        fault_ = static_cast<std::uint8_t>(out.fault_taken);
        stop(Phase::kFault, loop);
      } else if (experiment_.state() != ident::IdentState::kRunning) {
        stop(experiment_.state() == ident::IdentState::kDone ? Phase::kDone : Phase::kStopped, loop);
        lowered_ = true;
      } else if (experiment_.ticks() > 0) {
        phase_ = Phase::kRunning;
      }
    }
  }

  /// True when restore() has work: an ended experiment's monitors.
  bool restore_due() const { return restore_pending_ && !busy(); }

  /// Puts the two monitors back as they were at the start, once the valve
  /// is no longer driven (the supervisor refuses a configuration while it
  /// is); other changes the master made meanwhile are kept. Main context,
  /// tick masked (a configuration copy is too big for the tick's stack).
  void restore(Loop& loop) {
    if (!restore_due()) return;
    const supervisor::DeviceState st = loop.supervisor().state();
    if (supervisor::drives_valve(st) || st == supervisor::DeviceState::kFaultReaction) return;
    const auto& m = saved_.monitors;
    const supervisor::SupervisorConfig back = with_controller_monitors(
        loop.supervisor().config(), m[static_cast<std::size_t>(supervisor::Monitor::kFollowingError)].enabled,
        m[static_cast<std::size_t>(supervisor::Monitor::kInnovation)].enabled);
    if (loop.supervisor().configure(back)) restore_pending_ = false;
  }

  /// Where the experiment stands.
  Phase phase() const { return phase_; }
  /// True while armed or running.
  bool busy() const { return phase_ == Phase::kArmed || phase_ == Phase::kRunning; }
  /// True while the request is held lowered after an end.
  bool lowering() const { return lowered_; }

 private:
  void stop(Phase p, Loop& loop) {
    phase_ = p;
    loop.set_experiment(nullptr);
  }

  static protocol::Wire status(std::uint8_t request, protocol::Status s, std::uint8_t detail) {
    return protocol::encode(protocol::StatusReply{static_cast<protocol::Type>(request), s, detail});
  }

  ident::IdentExperiment experiment_{ident::IdentConfig{}};
  supervisor::SupervisorConfig saved_{};  // the monitors before the start
  Phase phase_ = Phase::kIdle;
  std::uint32_t duration_ticks_ = 0;
  std::uint8_t fault_ = 0;        // supervisor::FaultCode that ended it
  bool lowered_ = false;          // request held at DISABLED until the master's is
  bool restore_pending_ = false;  // saved_'s two monitors still to be put back
};

}  // namespace aquaservo::app
