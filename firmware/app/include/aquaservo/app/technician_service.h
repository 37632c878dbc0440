// The board's side of the technician functions (firmware/technician): the
// valve and polarity test's start / abort / get requests and its course
// through the supervised ticks, the null-offset measurement (ACTIVE, at
// rest, no move running: the mean valve command over its length; aborted
// when the axis leaves ACTIVE or a move starts), and the fault detail request (a fault
// history entry with the position the axis was at and its monitor's
// threshold and reaction now).
//
// Valve test course: the identification experiment's (ident_service.h).
// A start is accepted only in DISABLED (valve not driven, no drive request
// pending, no experiment armed) with settings that pass
// technician::check_start at the present position; it runs from the first
// tick the master requests ACTIVE (DISABLED -> HOLD -> ACTIVE as for any
// drive), the loop writing the test's command (times valve.sign) instead
// of the controller's. Every monitor stays on except following error and
// innovation, which judge a controller (the test is meant to leave its
// setpoint and runs no observer); the valve-direction monitor stays on,
// so a reversed valve trips it after its threshold's travel (0.1 mm by
// default) even before the test's own travel limit. It ends by itself
// (duration, travel limit: 0 V on that tick, DISABLED from the next), by
// an abort or a lowered request, or by a monitor (the supervisor's
// reaction). After an end the request stays lowered until the master's
// own request is DISABLED.
//
// Main context: handle(), restore() with the tick masked. Tick context:
// before_tick() and after_tick() around the loop's supervised tick.
#pragma once

#include <cstdint>

#include "aquaservo/app/monitor_lease.h"
#include "aquaservo/app/step_scalar.h"
#include "aquaservo/loop/supervisor_io.h"
#include "aquaservo/protocol/device_messages.h"
#include "aquaservo/protocol/technician_codec.h"
#include "aquaservo/supervisor/supervisor.h"
#include "aquaservo/technician/fault_context.h"
#include "aquaservo/technician/valve_test.h"

namespace aquaservo::app {

/// Technician functions for one loop (a loop::ControlLoop). Not
/// interrupt-safe: see the header comment for which call runs where.
template <class Loop>
class TechnicianService {
 public:
  using Phase = protocol::ValveTestPhase;

  /// True when type is a request of the technician group.
  static constexpr bool handles(std::uint8_t type) {
    namespace t = protocol::technician_msg;
    return type == std::uint8_t(t::kValveTestStart) || type == std::uint8_t(t::kValveTestAbort) ||
           type == std::uint8_t(t::kValveTestGet) || type == std::uint8_t(t::kFaultDetail) ||
           type == std::uint8_t(t::kNullOffsetStart) || type == std::uint8_t(t::kNullOffsetGet);
  }

  /// The fault history's entries recorded before the first tick (boot
  /// codes) are not faults with a position. Call once at construction.
  void boot(const Loop& loop) { faults_.start(loop.supervisor().history().total()); }

  /// Answers one request of the group. may_start: the application allows
  /// a drive from here (supervised ticks, no drive request pending, link
  /// not lost, no other experiment armed). Main context, tick masked.
  protocol::Wire handle(const protocol::Frame& f, Loop& loop, bool may_start) {
    namespace t = protocol::technician_msg;
    using protocol::Status;
    if (f.type == std::uint8_t(t::kFaultDetail)) return fault_detail(f, loop);
    if (f.type == std::uint8_t(t::kNullOffsetStart) || f.type == std::uint8_t(t::kNullOffsetGet))
      return null_offset(f, loop);
    if (f.type == std::uint8_t(t::kValveTestGet)) {
      if (f.length != 0) return status(f.type, Status::kBadFrame, 0);
      return protocol::encode(protocol::ValveTestReply{phase_, test_.result(), config_.voltage_v,
                                                       loop.axis().valve_sign, fault_});
    }
    if (f.type == std::uint8_t(t::kValveTestAbort)) {
      if (f.length != 0) return status(f.type, Status::kBadFrame, 0);
      if (busy()) stop(Phase::kAborted, loop, true);
      return status(f.type, Status::kOk, 0);
    }
    protocol::ValveTestStart s{};
    if (!protocol::decode(f, s)) return status(f.type, Status::kBadFrame, 0);
    if (busy()) return status(f.type, Status::kBusy, static_cast<std::uint8_t>(phase_));
    const supervisor::DeviceState st = loop.supervisor().state();
    if (!may_start || st != supervisor::DeviceState::kDisabled)
      return status(f.type, protocol::kBadState, static_cast<std::uint8_t>(st));
    const supervisor::SupervisorConfig& cfg = loop.supervisor().config();
    const technician::ValveTestError e =
        technician::check_start(s.config, cfg.soft_min_m, cfg.soft_max_m, as_float(loop.last_measurement().position_m));
    if (e != technician::ValveTestError::kOk)
      return status(f.type, Status::kBadValue, static_cast<std::uint8_t>(e));
    if (!lease_.take(loop)) return status(f.type, protocol::kBadState, static_cast<std::uint8_t>(st));
    config_ = s.config;
    test_ = technician::ValveTest(s.config);
    loop.set_valve_test(&test_);
    fault_ = 0;
    lowered_ = false;
    phase_ = Phase::kArmed;
    return status(f.type, Status::kOk, 0);
  }

  /// The master's inputs as the coming tick's supervisor is to see them:
  /// a request below ACTIVE ends a running test, and after an end the
  /// request stays lowered until the master's is DISABLED. Tick context.
  loop::MasterInputs before_tick(const loop::MasterInputs& m, Loop& loop) {
    using S = supervisor::DeviceState;
    const S req = supervisor::requested_state(m.control_word);
    if ((phase_ == Phase::kRunning && req != S::kActive) || (phase_ == Phase::kArmed && req == S::kHold))
      stop(Phase::kAborted, loop, true);
    if (lowered_ && req == S::kDisabled) lowered_ = false;  // handed back to the master
    loop::MasterInputs e = m;
    if (lowered_) e.control_word = supervisor::ControlWord::kRequestDisabled;
    return e;
  }

  /// Follows the test through the tick the loop just ran, and notes the
  /// position of a fault the tick recorded. Tick context.
  void after_tick(const supervisor::TickOutputs& out, Loop& loop) {
    const supervisor::FaultHistory& h = loop.supervisor().history();
    faults_.observe(h.total(), h.at(0).tick, as_float(loop.last_measurement().position_m));
    if (null_phase_ == protocol::NullOffsetPhase::kRunning) {
      if (out.state != supervisor::DeviceState::kActive || loop.generator().moving()) {
        null_phase_ = protocol::NullOffsetPhase::kAborted;
      } else {
        meter_.add(loop.last_output_v(), as_float(loop.last_measurement().position_m));
        if (meter_.result().done) null_phase_ = protocol::NullOffsetPhase::kDone;
      }
    }
    if (!busy()) return;
    if (supervisor::is_fault(out.state)) {
      fault_ = static_cast<std::uint8_t>(out.fault_taken);
      test_.stop();
      stop(Phase::kFault, loop, false);
    } else if (test_.state() != technician::ValveTestState::kRunning) {
      stop(test_.state() == technician::ValveTestState::kDone ? Phase::kDone : Phase::kTravel, loop, true);
    } else if (test_.result().ticks > 0) {
      phase_ = Phase::kRunning;
    }
  }

  /// True when restore() has work: an ended test's monitors.
  bool restore_due() const { return lease_.held() && !busy(); }
  /// Puts the two monitors back once the valve is no longer driven. Main
  /// context, tick masked.
  void restore(Loop& loop) {
    if (restore_due()) lease_.give_back(loop);
  }

  /// Where the valve test stands.
  Phase phase() const { return phase_; }
  /// True while armed or running.
  bool busy() const { return phase_ == Phase::kArmed || phase_ == Phase::kRunning; }

 private:
  protocol::Wire fault_detail(const protocol::Frame& f, const Loop& loop) const {
    protocol::FaultDetailRead r{};
    if (!protocol::decode(f, r)) return status(f.type, protocol::Status::kBadFrame, 0);
    const supervisor::FaultHistory& h = loop.supervisor().history();
    const supervisor::FaultRecord e = h.at(r.index);
    protocol::FaultDetail d{r.index, static_cast<std::uint8_t>(h.size()), static_cast<std::uint8_t>(e.code),
                            e.tick, e.value, false, 0.0f, false, 0.0f, 0};
    if (r.index < h.size() && !supervisor::is_reset_code(d.code)) {
      d.position_known = faults_.find(e.tick, d.position_m);
      const supervisor::MonitorConfig& m =
          loop.supervisor().config().monitors[static_cast<std::size_t>(supervisor::monitor_of(e.code))];
      d.monitor_enabled = m.enabled;
      d.threshold = m.threshold;
      d.reaction = static_cast<std::uint8_t>(m.reaction);
    }
    return protocol::encode(d);
  }

  // Null offset: a start in ACTIVE with no move running, no valve test.
  protocol::Wire null_offset(const protocol::Frame& f, const Loop& loop) {
    using protocol::Status;
    if (f.type == std::uint8_t(protocol::technician_msg::kNullOffsetGet)) {
      if (f.length != 0) return status(f.type, Status::kBadFrame, 0);
      return protocol::encode(
          protocol::NullOffsetReply{null_phase_, null_ticks_, meter_.result(), loop.axis().valve_null_offset_v});
    }
    protocol::NullOffsetStart s{};
    if (!protocol::decode(f, s)) return status(f.type, Status::kBadFrame, 0);
    using R = technician::NullOffsetRanges;
    if (!(s.ticks >= R::kMinTicks && s.ticks <= R::kMaxTicks))
      return status(f.type, Status::kBadValue, static_cast<std::uint8_t>(technician::NullOffsetError::kTicks));
    const supervisor::DeviceState st = loop.supervisor().state();
    if (st != supervisor::DeviceState::kActive || busy())
      return status(f.type, protocol::kBadState, static_cast<std::uint8_t>(st));
    if (loop.generator().moving())
      return status(f.type, Status::kBadValue, static_cast<std::uint8_t>(technician::NullOffsetError::kMoving));
    meter_ = technician::NullOffsetMeter(s.ticks);
    null_ticks_ = s.ticks;
    null_phase_ = protocol::NullOffsetPhase::kRunning;
    return status(f.type, Status::kOk, 0);
  }

  // lower: hold the request at DISABLED until the master's own is.
  void stop(Phase p, Loop& loop, bool lower) {
    phase_ = p;
    loop.set_valve_test(nullptr);
    if (lower) lowered_ = true;
  }

  static protocol::Wire status(std::uint8_t request, protocol::Status s, std::uint8_t detail) {
    return protocol::encode(protocol::StatusReply{static_cast<protocol::Type>(request), s, detail});
  }

  technician::ValveTest test_{};
  technician::ValveTestConfig config_{};
  technician::FaultContext faults_{};
  MonitorLease<Loop> lease_{};
  technician::NullOffsetMeter meter_{};
  std::uint32_t null_ticks_ = 0;
  protocol::NullOffsetPhase null_phase_ = protocol::NullOffsetPhase::kIdle;
  Phase phase_ = Phase::kIdle;
  std::uint8_t fault_ = 0;   // supervisor::FaultCode that ended the test
  bool lowered_ = false;     // request held at DISABLED until the master's is
};

}  // namespace aquaservo::app
