// The plant with a second-order valve stage in front of it:
//   x_v'' = w_v^2 (u - x_v) - 2 z_v w_v x_v',   the cylinder driven by x_v,
// states [position, velocity, acceleration, x_v (volts equivalent), x_v'].
// A data sheet gives the valve's -90 deg frequency f; for this stage the
// phase is -90 deg exactly at w = w_v, so w_v = 2 pi f whatever z_v.
// Shared by the host's linear plant (exact ZOH of these matrices) and the
// design check. Pure, constexpr.
#pragma once

#include "aquaservo/core/linalg.h"
#include "aquaservo/core/model.h"

namespace aquaservo::core {

/// A second-order valve stage; w_rad_s = 0 is the ideal valve.
struct ValveParams {
  double w_rad_s = 0.0;   ///< natural frequency w_v = 2 pi x the -90 deg frequency
  double damping = 0.7;   ///< z_v
  /// True for a valve with dynamics.
  constexpr bool dynamic() const { return w_rad_s > 0.0; }
};

/// The valve of a data sheet's -90 deg frequency (Hz) and damping ratio.
constexpr ValveParams valve_of(double bandwidth_hz, double damping) {
  return {2.0 * 3.14159265358979323846 * bandwidth_hz, damping};
}

/// Continuous system matrix of the 5-state plant with the valve.
constexpr Mat<double, 5, 5> valve_plant_matrix(const PlantParams& p, const ValveParams& v) {
  const Mat<double, 3, 3> a3 = system_matrix(p);
  const Vec<double, 3> b3 = input_matrix(p);
  Mat<double, 5, 5> a{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a(i, j) = a3(i, j);
    a(i, 3) = b3(i, 0);
  }
  a(3, 4) = 1.0;
  a(4, 3) = -v.w_rad_s * v.w_rad_s;
  a(4, 4) = -2.0 * v.damping * v.w_rad_s;
  return a;
}

/// Continuous input matrix of the 5-state plant: u drives the spool.
constexpr Vec<double, 5> valve_plant_input(const ValveParams& v) {
  Vec<double, 5> b{};
  b(4, 0) = v.w_rad_s * v.w_rad_s;
  return b;
}

}  // namespace aquaservo::core
