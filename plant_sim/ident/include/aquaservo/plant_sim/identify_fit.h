// Fitting Kqa, wn and delta of G(s) = Kqa wn^2 / (s (s^2 + 2 delta wn s +
// wn^2)) to a trace: measured position y and applied valve voltage u, one
// row per 1 ms tick. Method (docs/commissioning.md, "Identification"):
// an output-error fit. The model is the exact zero-order-hold
// discretisation of G driven by the recorded u plus a constant valve null
// offset, from a free initial state. Start: on a log grid of (wn, delta)
// over the accepted ranges the output is linear in (x0, v0, a0, Kqa,
// Kqa u_off), solved by least squares; the best grid point starts a
// Levenberg-Marquardt (damped Gauss-Newton) fit of all seven parameters
// (Kqa, wn, delta in logarithms).
// Closed loop: u is known exactly, the model is strictly proper, and the
// noise is on the measurement only, so the output error at the true
// parameters is the sensor noise, uncorrelated with the past inputs that
// predict it: the fit is consistent although u depends on past y.
#pragma once

#include <string>
#include <vector>

#include "aquaservo/core/model.h"

namespace aquaservo::plant_sim {

/// Outcome of identify().
struct IdentFit {
  core::PlantParams plant{};     ///< the fitted Kqa, wn, delta
  core::PlantParams std_dev{};   ///< 1-sigma standard errors (same units)
  core::PlantParams start{};     ///< the grid start
  double offset_v = 0.0;         ///< fitted valve null offset, volts
  double x0_m = 0.0;             ///< fitted initial position
  double rms_residual_m = 0.0;   ///< RMS of y - y_model
  int iterations = 0;            ///< Levenberg-Marquardt iterations
  bool ok = false;
  std::string error;             ///< why not ok
};

/// Fits y (m) against u (V), samples ts_s apart (u_k held over [k, k+1)).
/// Needs at least 100 samples and an input that excites the plant.
IdentFit identify(const std::vector<double>& y_m, const std::vector<double>& u_v, double ts_s);

}  // namespace aquaservo::plant_sim
