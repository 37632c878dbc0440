// The actuator model of Duarte & Cunha, eq. (1)-(3): a valve-driven
// cylinder as the third-order linear system
//   G(s) = Kqa wn^2 / (s (s^2 + 2 delta wn s + wn^2)),
// with state x = [position m, velocity m/s, acceleration m/s^2] and input
// u = valve-card voltage in volts.
#pragma once

#include "aquaservo/core/linalg.h"

namespace aquaservo::core {

/// Physical parameters of the third-order model. Plain data; the plant
/// simulator scales copies of it for the uncertainty studies.
struct PlantParams {
  double kqa_mps_per_v;  ///< hydraulic gain: steady piston speed per volt
  double wn_rad_s;       ///< undamped natural frequency of the oil/water column
  double delta;          ///< damping ratio (dimensionless)
};

/// Makinen's identified parameters (m = 850 kg), giving eq. (2):
/// 324 / (s^3 + 36 s^2 + 32400 s).
inline constexpr PlantParams kNominalPlant{0.01, 180.0, 0.1};

/// Control period: the loop runs at 1 kHz.
inline constexpr double kControlPeriodS = 1e-3;

/// Valve-card input range: commands are saturated to +/- this many volts.
inline constexpr double kSupplyLimitV = 10.0;

/// Continuous system matrix A of eq. (3) in companion form.
constexpr Mat<double, 3, 3> system_matrix(const PlantParams& p) {
  Mat<double, 3, 3> a{};
  a(0, 1) = 1.0;
  a(1, 2) = 1.0;
  a(2, 1) = -p.wn_rad_s * p.wn_rad_s;
  a(2, 2) = -2.0 * p.delta * p.wn_rad_s;
  return a;
}

/// Continuous input matrix B of eq. (3): only the acceleration is driven.
constexpr Vec<double, 3> input_matrix(const PlantParams& p) {
  Vec<double, 3> b{};
  b(2, 0) = p.kqa_mps_per_v * p.wn_rad_s * p.wn_rad_s;
  return b;
}

/// Output matrix C: the position sensor sees x1 only.
constexpr RowVec<double, 3> output_matrix() {
  RowVec<double, 3> c{};
  c(0, 0) = 1.0;
  return c;
}

}  // namespace aquaservo::core
