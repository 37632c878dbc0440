// The two monitors an open-loop function on the board switches off while
// it drives the valve in place of the controller: following error (the
// function is meant to leave the setpoint) and innovation (no observer
// runs). Every other monitor stays on. take() saves how the two were and
// switches them off; give_back() restores them once the valve is no
// longer driven (the supervisor refuses a configuration while it is),
// keeping any other change the master made meanwhile. Used by the
// technician's valve test (technician_service.h); the identification
// experiment (ident_service.h) switches the same two with
// with_controller_monitors().
#pragma once

#include <cstddef>

#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/supervisor.h"

namespace aquaservo::app {

/// cfg with the following-error and innovation monitors switched as given.
inline supervisor::SupervisorConfig with_controller_monitors(supervisor::SupervisorConfig cfg, bool following,
                                                             bool innovation) {
  cfg.monitors[static_cast<std::size_t>(supervisor::Monitor::kFollowingError)].enabled = following;
  cfg.monitors[static_cast<std::size_t>(supervisor::Monitor::kInnovation)].enabled = innovation;
  return cfg;
}

/// The lease of the two controller monitors for one loop (a loop::ControlLoop).
/// Main context, tick masked (a configuration copy is too big for the tick's stack).
template <class Loop>
class MonitorLease {
 public:
  /// Saves the two monitors' switches and turns them off; false (nothing
  /// changed) where the supervisor refuses the configuration.
  bool take(Loop& loop) {
    give_back(loop);  // a previous lease, if nothing gave it back yet
    const supervisor::SupervisorConfig& cfg = loop.supervisor().config();
    const auto& m = cfg.monitors;
    following_ = m[static_cast<std::size_t>(supervisor::Monitor::kFollowingError)].enabled;
    innovation_ = m[static_cast<std::size_t>(supervisor::Monitor::kInnovation)].enabled;
    if (!loop.supervisor().configure(with_controller_monitors(cfg, false, false))) return false;
    held_ = true;
    return true;
  }

  /// Puts the two monitors back when the valve is not driven; stays held
  /// (try again later) while it is.
  void give_back(Loop& loop) {
    if (!held_) return;
    const supervisor::DeviceState st = loop.supervisor().state();
    if (supervisor::drives_valve(st) || st == supervisor::DeviceState::kFaultReaction) return;
    if (loop.supervisor().configure(with_controller_monitors(loop.supervisor().config(), following_, innovation_)))
      held_ = false;
  }

  /// True between a take() and the give_back() that restored them.
  bool held() const { return held_; }

 private:
  bool following_ = true;
  bool innovation_ = true;
  bool held_ = false;
};

}  // namespace aquaservo::app
