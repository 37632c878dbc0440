// The nonlinear cylinder as a lockstep plant: fixed-step RK4 with a
// number of sub-steps per control period, the valve voltage held over
// the period (zero-order hold, as the DAC does). Host-only.
#pragma once

#include "aquaservo/plant_sim/cylinder.h"
#include "aquaservo/plant_sim/plant_model.h"

namespace aquaservo::plant_sim {

/// Default RK4 sub-steps per 1 ms control period (h = 0.1 ms); the error
/// against 10x finer steps is stated in docs/nonlinear_model.md and tested.
inline constexpr int kDefaultNonlinearSubsteps = 10;

/// Nonlinear cylinder stepped one control period at a time. Allocation-free
/// per step; time is the caller's tick count.
class NonlinearPlant final : public PlantModel {
 public:
  /// params as given (see nonlinear_defaults()); substeps >= 1 RK4 steps
  /// of period_s / substeps each per advance().
  NonlinearPlant(const CylinderParams& params, double period_s,
                 int substeps = kDefaultNonlinearSubsteps);

  /// At rest at position_m: v = 0, spool centred, chamber pressures that
  /// balance the piston (A1 p1 = A2 p2) as the valve's flows leave them
  /// after a motion (p1 = ps A2 / (A1 + A2) for a matched valve).
  void reset_at_rest(double position_m) override;
  /// Integrates the ODE over one period with valve_v held.
  void advance(double valve_v) override;
  /// [position m, velocity m/s, acceleration m/s^2]; acceleration is the
  /// ODE's v' at the current state and the last applied voltage.
  const core::Vec<double, 3>& state() const override { return out_; }

  /// Jams the piston where it is: position held, velocity 0; the chamber
  /// pressures and the spool keep their dynamics.
  void block() override;

  /// Full ODE state (pressures, spool), for tests and analysis.
  const CylinderState& ode_state() const { return s_; }
  /// Replaces the ODE state (tests: start from an equilibrium).
  void set_ode_state(const CylinderState& s, double valve_v);
  /// The parameters the plant runs.
  const CylinderParams& params() const { return p_; }

 private:
  void refresh_output(double valve_v);

  CylinderParams p_;
  double h_s_;
  int substeps_;
  CylinderState s_{};
  core::Vec<double, 3> out_{};
  bool blocked_ = false;
  double blocked_at_m_ = 0.0;
};

}  // namespace aquaservo::plant_sim
