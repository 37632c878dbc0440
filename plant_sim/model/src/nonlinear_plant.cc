#include "aquaservo/plant_sim/nonlinear_plant.h"

#include <algorithm>

namespace aquaservo::plant_sim {
namespace {

// Cavitation is not modelled beyond this floor: a chamber pressure cannot
// fall below about 0 Pa absolute (-1 bar gauge).
constexpr double kMinPressurePa = -1.0e5;

CylinderState axpy(const CylinderState& s, double h, const CylinderState& d) {
  CylinderState r;
  for (int i = 0; i < kCylinderStates; ++i) r.z[i] = s.z[i] + h * d.z[i];
  return r;
}

}  // namespace

NonlinearPlant::NonlinearPlant(const CylinderParams& params, double period_s, int substeps)
    : p_(params), h_s_(period_s / (substeps < 1 ? 1 : substeps)), substeps_(substeps < 1 ? 1 : substeps) {
  reset_at_rest(0.5 * p_.stroke_m);
}

void NonlinearPlant::reset_at_rest(double position_m) {
  blocked_ = false;
  s_ = CylinderState{};
  s_.z[0] = position_m;
  const double a1 = p_.piston_area_m2, a2 = p_.annulus_area_m2;
  s_.z[2] = p_.tank_pa + (p_.supply_pa - p_.tank_pa) * a2 / (a1 + a2);
  s_.z[3] = s_.z[2] * a1 / a2;
  refresh_output(0.0);
}

void NonlinearPlant::set_ode_state(const CylinderState& s, double valve_v) {
  s_ = s;
  refresh_output(valve_v);
}

void NonlinearPlant::advance(double valve_v) {
  const double h = h_s_;
  for (int i = 0; i < substeps_; ++i) {
    const CylinderState k1 = cylinder_derivative(p_, s_, valve_v);
    const CylinderState k2 = cylinder_derivative(p_, axpy(s_, 0.5 * h, k1), valve_v);
    const CylinderState k3 = cylinder_derivative(p_, axpy(s_, 0.5 * h, k2), valve_v);
    const CylinderState k4 = cylinder_derivative(p_, axpy(s_, h, k3), valve_v);
    for (int j = 0; j < kCylinderStates; ++j)
      s_.z[j] += h / 6.0 * (k1.z[j] + 2.0 * k2.z[j] + 2.0 * k3.z[j] + k4.z[j]);
    s_.z[2] = std::max(s_.z[2], kMinPressurePa);
    s_.z[3] = std::max(s_.z[3], kMinPressurePa);
    if (blocked_) {
      s_.z[0] = blocked_at_m_;
      s_.z[1] = 0.0;
    }
  }
  refresh_output(valve_v);
}

void NonlinearPlant::block() {
  blocked_ = true;
  blocked_at_m_ = s_.z[0];
}

void NonlinearPlant::refresh_output(double valve_v) {
  double a = 0.0;
  cylinder_derivative(p_, s_, valve_v, &a);
  out_(0, 0) = s_.z[0];
  out_(1, 0) = s_.z[1];
  out_(2, 0) = blocked_ ? 0.0 : a;
}

}  // namespace aquaservo::plant_sim
