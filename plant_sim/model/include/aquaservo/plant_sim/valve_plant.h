// The linear plant behind a second-order valve (core/valve_model.h),
// discretised exactly: the zero-order hold of the 5-state system over one
// control period (no sub-step approximation; the valve and the cylinder
// share one matrix exponential). Host-only; allocation-free per step.
// Used for every run with --params whose valve.bandwidth_hz > 0.
#pragma once

#include "aquaservo/core/design.h"
#include "aquaservo/core/valve_model.h"
#include "aquaservo/plant_sim/plant_model.h"

namespace aquaservo::plant_sim {

/// Linear plant with valve dynamics, stepped once per control period.
class ValvePlant final : public PlantModel {
 public:
  /// The plant `params` behind the valve `valve` (valve.dynamic() true),
  /// sampled at period_s.
  ValvePlant(const core::PlantParams& params, const core::ValveParams& valve, double period_s)
      : zoh_(core::c2d_zoh(core::valve_plant_matrix(params, valve), core::valve_plant_input(valve),
                           period_s)) {}

  /// Places the plant at rest at position_m, the spool centred.
  void reset_at_rest(double position_m) override {
    x_ = core::Vec<double, 5>{};
    x_(0, 0) = position_m;
    copy_out();
  }
  /// Holds valve_v over one control period (ZOH) and advances the state.
  void advance(double valve_v) override {
    x_ = zoh_.phi * x_ + valve_v * zoh_.gamma;
    if (blocked_) {  // a jammed piston: held at rest; the spool keeps moving
      for (int i = 0; i < 3; ++i) x_(i, 0) = 0.0;
      x_(0, 0) = blocked_at_m_;
    }
    copy_out();
  }
  /// Blocks the piston where it is (fault injection: load jam).
  void block() override {
    blocked_ = true;
    blocked_at_m_ = x_(0, 0);
  }
  /// True state [position m, velocity m/s, acceleration m/s^2].
  const core::Vec<double, 3>& state() const override { return out_; }
  /// Spool position in volts of command equivalent.
  double spool_v() const { return x_(3, 0); }

 private:
  void copy_out() {
    for (int i = 0; i < 3; ++i) out_(i, 0) = x_(i, 0);
  }
  core::Discrete<5> zoh_;
  core::Vec<double, 5> x_{};
  core::Vec<double, 3> out_{};
  bool blocked_ = false;
  double blocked_at_m_ = 0.0;
};

}  // namespace aquaservo::plant_sim
