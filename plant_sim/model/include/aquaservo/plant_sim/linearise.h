// Linearisation of the nonlinear cylinder at an equilibrium and the fit of
// the paper's third-order model to it; the calibration of the default
// parameters uses the same fit. Host-only.
#pragma once

#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/cylinder.h"

namespace aquaservo::plant_sim {

/// The operating point of the linearisation: piston balanced (A1 p1 =
/// A2 p2) at a position with v = 0 and the spool centred, at the chamber
/// pressures slow steady motion leaves (the mean of the extend and retract
/// values; p1 = ps A2 / (A1 + A2) for a matched valve and pt = 0). With
/// internal leakage this is a quasi-equilibrium: the leakage drifts the
/// pressures on a time scale of V / (beta c_leak) (seconds).
struct Equilibrium {
  CylinderState state;  ///< v = 0, spool centred
  double valve_v;       ///< 0 V
  bool ok;              ///< both pressure equations bracketed
};

/// The operating point at position_m (see Equilibrium).
Equilibrium operating_point(const CylinderParams& p, double position_m);

/// The third-order model fitted to a linearisation, and how well it fits.
struct LinearFit {
  core::PlantParams plant;  ///< Kqa, wn, delta of the fit
  double max_rel_error;     ///< max |H_fit / H - 1| over the fit band
  Equilibrium eq;           ///< the operating point
  bool ok;
};

/// Linearises the ODE at the mid-stroke operating point (numerical
/// Jacobian, central differences, averaged over the two sides of the
/// valve's kink at x_v = 0) and fits Kqa wn^2 / (s^2 + 2 delta wn s + wn^2) to
/// its velocity-per-volt frequency response over 5..300 rad/s (the closed loop's band: poles -100, -300) (linear
/// least squares on 1/H, weighted by |H|). The Coulomb term is left out:
/// its tanh slope at v = 0 is a smoothing artefact, and a sliding piston
/// (|v| >> v_s) sees no incremental Coulomb damping.
LinearFit linearise_mid_stroke(const CylinderParams& p);

/// The same linearisation and fit at position_m (0 = retracted end stop):
/// a data-sheet axis is checked where its wn is lowest.
LinearFit linearise_at(const CylinderParams& p, double position_m);

/// p with dead volume, A-side valve coefficient and viscous friction
/// chosen (Newton on the fit) so that linearise_mid_stroke() gives target.
/// ok false if it did not converge to 1e-9 relative.
CylinderParams calibrate(const CylinderParams& p, const core::PlantParams& target, bool* ok = nullptr);

/// The documented default cylinder calibrated to the paper's plant
/// (Kqa = 0.01 m/s/V, wn = 180 rad/s, delta = 0.1).
CylinderParams nonlinear_defaults();

}  // namespace aquaservo::plant_sim
