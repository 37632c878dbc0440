// The simulated actuator: the paper's linear model, discretised exactly
// with a zero-order hold on the valve voltage. Host-only (double, STL ok),
// but allocation-free per step so it can sit inside a real-time loop.
#pragma once

#include "aquaservo/core/design.h"
#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/plant_model.h"

namespace aquaservo::plant_sim {

/// Multiplicative errors of the true plant against the nominal model the
/// controller was designed for (section 5's robustness study).
struct PlantScales {
  double kqa = 1.0;    ///< Kqa multiplier (1.2 = +20 %)
  double wn = 1.0;     ///< wn multiplier
  double delta = 1.0;  ///< damping multiplier
};

/// Nominal parameters with the scales applied.
constexpr core::PlantParams scaled(const core::PlantParams& p, const PlantScales& s) {
  return {p.kqa_mps_per_v * s.kqa, p.wn_rad_s * s.wn, p.delta * s.delta};
}

/// Linear plant stepped one control period at a time in lockstep with the
/// controller. Time is the integer tick count; nothing here reads a clock.
class Plant final : public PlantModel {
 public:
  /// Discretises params over period_s / substeps; substeps > 1 lets a
  /// later fault model act inside a period (results agree within 1e-12 m).
  Plant(const core::PlantParams& params, double period_s, int substeps = 1)
      : zoh_(core::c2d_zoh(core::system_matrix(params), core::input_matrix(params),
                           period_s / substeps)),
        substeps_(substeps) {}

  /// Places the plant at rest at position_m.
  void reset_at_rest(double position_m) override {
    x_ = core::Vec<double, 3>{};
    x_(0, 0) = position_m;
  }
  /// Holds valve_v over one control period (ZOH) and advances the state.
  void advance(double valve_v) override {
    for (int i = 0; i < substeps_; ++i) x_ = zoh_.phi * x_ + valve_v * zoh_.gamma;
    if (blocked_) {  // a jammed piston: position held, at rest whatever the valve does
      x_ = core::Vec<double, 3>{};
      x_(0, 0) = blocked_at_m_;
    }
  }
  /// Blocks the piston where it is (fault injection: load jam).
  void block() override {
    blocked_ = true;
    blocked_at_m_ = x_(0, 0);
  }
  /// True state [position m, velocity m/s, acceleration m/s^2].
  const core::Vec<double, 3>& state() const override { return x_; }

 private:
  core::Discrete<3> zoh_;
  int substeps_;
  core::Vec<double, 3> x_{};
  bool blocked_ = false;
  double blocked_at_m_ = 0.0;
};

}  // namespace aquaservo::plant_sim
