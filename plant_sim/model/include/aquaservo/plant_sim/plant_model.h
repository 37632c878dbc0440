// The plant interface the lockstep runners drive: the linear model of the
// paper (Plant) and the nonlinear cylinder (NonlinearPlant) both implement
// it, so the host backend, the sensors and the PIL harness take either.
#pragma once

#include "aquaservo/core/linalg.h"

namespace aquaservo::plant_sim {

/// A simulated actuator advanced one control period per call. Time is the
/// caller's tick count; no implementation reads a clock. Not thread-safe.
class PlantModel {
 public:
  virtual ~PlantModel() = default;
  /// Places the plant at rest at position_m (metres).
  virtual void reset_at_rest(double position_m) = 0;
  /// Holds valve_v (volts) over one control period and advances the state.
  virtual void advance(double valve_v) = 0;
  /// Blocks the piston where it is (fault injection: load jam); it stays
  /// at rest there whatever the valve does.
  virtual void block() = 0;
  /// True state [position m, velocity m/s, acceleration m/s^2].
  virtual const core::Vec<double, 3>& state() const = 0;
  /// Piston position, metres.
  double position_m() const { return state()(0, 0); }
};

}  // namespace aquaservo::plant_sim
