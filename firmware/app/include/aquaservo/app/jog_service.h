// The board's side of the jog (technician/jog.h): the kJog request and
// the deadman through the supervised ticks.
//
// A jog frame with a non-zero velocity is accepted in ACTIVE only (like a
// setpoint), with no identification or valve test armed, and checked
// (technician::check_jog) against the profile's speed limit (the
// compiled-in motion::default_limits(): 0.09 m/s, 9 m/s^2, 1620 m/s^3 on
// the nominal plant) and the room
// to the soft limit in its direction. The first one plans a profiled move
// to that soft limit (kLimitMarginM inside it) at the jog's speed with the
// profile's acceleration and jerk, and hands its target to the supervisor
// as the master's setpoint (as a move does); a repeated one with the same
// velocity only refreshes the deadman; another velocity replans. A zero
// velocity, a reversal, or the deadman (no jog frame for half the link
// monitor's timeout, counted in supervised ticks) releases it: a move from
// the reference's present state to where the profile's deceleration stops
// it. Leaving ACTIVE ends it (the supervisor's state decides the rest), and
// so does its move coming to rest (at the soft limit, or after a release).
//
// Main context: handle(), release_due()/release() with the tick masked.
// Tick context: tick() after the loop's supervised tick.
#pragma once

#include <cstdint>

#include "aquaservo/protocol/technician_codec.h"
#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/supervisor.h"
#include "aquaservo/technician/jog.h"

namespace aquaservo::app {

/// Jog for one loop (a loop::ControlLoop). Not interrupt-safe.
template <class Loop>
class JogService {
 public:
  /// True for the jog request.
  static constexpr bool handles(std::uint8_t type) { return type == std::uint8_t(protocol::technician_msg::kJog); }

  /// Answers a jog frame. may_jog: no experiment or test is armed. accept
  /// (target_m) tells the supervisor the move's target as the master's
  /// setpoint and counts the frame as the master heard. timeout_ticks: the
  /// deadman. Main context, tick masked.
  template <class Accept>
  protocol::Wire handle(const protocol::Frame& f, Loop& loop, bool may_jog, std::uint32_t timeout_ticks,
                        Accept accept) {
    using protocol::Status;
    protocol::JogRequest j{};
    if (!protocol::decode(f, j)) return status(f.type, Status::kBadFrame, 0);
    const supervisor::DeviceState st = loop.supervisor().state();
    if (j.velocity_mps == 0.0f) {  // release (a release of nothing is fine)
      if (deadman_.active()) release(loop, accept);
      return status(f.type, Status::kOk, 0);
    }
    if (!may_jog || st != supervisor::DeviceState::kActive)
      return status(f.type, protocol::kBadState, static_cast<std::uint8_t>(st));
    if (deadman_.active() && j.velocity_mps == velocity_mps_) {
      deadman_.heard(timeout_ticks);
      accept(target_m_);
      return status(f.type, Status::kOk, 0);
    }
    if (deadman_.active() && (j.velocity_mps > 0.0f) != (velocity_mps_ > 0.0f)) {
      release(loop, accept);  // a reversal stops first; the next frame jogs back
      return status(f.type, Status::kOk, 0);
    }
    const supervisor::SupervisorConfig& cfg = loop.supervisor().config();
    const motion::Limits l = limits(j.velocity_mps);
    const technician::JogError e = technician::check_jog(j.velocity_mps, loop.reference().position_m,
                                                         cfg.soft_min_m, cfg.soft_max_m, kProfile);
    if (e != technician::JogError::kOk) return status(f.type, Status::kBadValue, static_cast<std::uint8_t>(e));
    const float target_m = technician::jog_target_m(j.velocity_mps, cfg.soft_min_m, cfg.soft_max_m);
    if (!loop.move_to(target_m, l)) return status(f.type, Status::kBadValue, static_cast<std::uint8_t>(technician::JogError::kSpeed));
    velocity_mps_ = j.velocity_mps;
    target_m_ = target_m;
    deadman_.heard(timeout_ticks);
    accept(target_m);
    return status(f.type, Status::kOk, 0);
  }

  /// After a supervised tick: counts the deadman; a jog ends with ACTIVE
  /// and once its move is at rest (at the soft limit, or stopped). Tick context.
  void tick(supervisor::DeviceState st, const Loop& loop) {
    if (st != supervisor::DeviceState::kActive || !loop.generator().moving()) deadman_.release();
    deadman_.tick();
  }

  /// True when the master fell silent during a jog (release() is due).
  bool release_due() const { return deadman_.due(); }

  /// Stops the jog with the profile's deceleration: a move from the
  /// reference's present state to its stopping point. Main context, tick masked.
  template <class Accept>
  void release(Loop& loop, Accept accept) {
    deadman_.release();
    const core::Reference<float>& r = loop.reference();
    const motion::Limits& l = loop.generator().limits();
    const float d = technician::stop_distance_m(r.velocity_mps, l);
    const float stop_m = r.position_m + (r.velocity_mps > 0.0f ? d : -d);
    // Inside the jog's own target (the soft limit's margin) whatever the bound.
    const float target_m = velocity_mps_ > 0.0f ? (stop_m < target_m_ ? stop_m : target_m_)
                                                : (stop_m > target_m_ ? stop_m : target_m_);
    if (loop.move_to(target_m, l)) accept(target_m);
  }

  /// True while a jog runs.
  bool active() const { return deadman_.active(); }

 private:
  // The profile's acceleration and jerk (the compiled-in profile,
  // motion::default_limits(), as a move without limits of its own) at the jog's speed.
  static motion::Limits limits(float velocity_mps) {
    motion::Limits l = kProfile;
    l.velocity_mps = velocity_mps < 0.0f ? -velocity_mps : velocity_mps;
    return l;
  }

  static protocol::Wire status(std::uint8_t request, protocol::Status s, std::uint8_t detail) {
    return protocol::encode(protocol::StatusReply{static_cast<protocol::Type>(request), s, detail});
  }

  static constexpr motion::Limits kProfile = motion::default_limits();  // computed at compile time
  technician::JogDeadman deadman_{};
  float velocity_mps_ = 0.0f;  // of the running jog
  float target_m_ = 0.0f;      // its soft-limit target
};

}  // namespace aquaservo::app
