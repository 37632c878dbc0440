// Nonlinear valve-controlled single-rod water cylinder: parameters, state
// and the right-hand side of its ODE. Equations, parameter sources and the
// linearisation are in docs/nonlinear_model.md. Host-only (double, libm).
//
//   spool    x_v = u / u_max (order 0), tau x_v' = u/u_max - x_v (order 1),
//            x_v'' = w_v^2 (u/u_max - x_v) - 2 z_v w_v x_v' (order 2)
//   valve    q per metering edge = Kv * opening * sqrt(dp) with the sign of dp
//   chambers V1(x) = V01 + A1 x, V2(x) = V02 + A2 (L - x)
//            p1' = beta / V1 (q1 - A1 v - q_leak), p2' = beta / V2 (q2 + A2 v + q_leak)
//            q_leak = c_leak (p1 - p2)
//   load     m v' = A1 p1 - A2 p2 - b v - Fc tanh(v / v_s) + F_stop(x, v)
#pragma once

namespace aquaservo::plant_sim {

/// Physical parameters of the nonlinear cylinder, SI units throughout.
/// Defaults: see nonlinear_defaults(), which fits the three free
/// parameters (dead volume, valve coefficient, viscous friction) so the
/// mid-stroke linearisation is the paper's Kqa, wn, delta.
struct CylinderParams {
  // Cylinder and load.
  double stroke_m = 0.5;            ///< L: piston travel, 0 = retracted end stop
  double piston_area_m2 = 1.9635e-3;  ///< A1: 50 mm bore
  double annulus_area_m2 = 1.3477e-3; ///< A2: 50 mm bore, 28 mm rod
  double dead_volume_m3 = 2.0e-5;   ///< V01 = V02: ports and hoses (start value; calibrated)
  double dead_volume_b_m3 = -1.0;   ///< V02 when >= 0 (a data sheet's rod side); < 0: V02 = V01
  double mass_kg = 850.0;           ///< moving mass (Makinen's rig, the paper's m)
  // Fluid.
  double bulk_modulus_pa = 2.2e9;   ///< beta: tap water at 20 C
  double leak_m3_per_s_pa = 2.0e-13;  ///< c_leak: internal (cross-piston) leakage
  // Supply.
  double supply_pa = 14.0e6;        ///< ps: 140 bar water power unit
  double tank_pa = 0.0;             ///< pt: gauge
  // Valve.
  double input_limit_v = 10.0;      ///< card voltage for full spool opening
  double kv_m3_per_s_sqrt_pa = 7.0e-8;  ///< Kv of the A-side edges (P->A, A->T) (start; calibrated)
  double kv_ratio = -1.0;           ///< B-side Kv / A-side Kv; < 0: A2/A1 (matched valve)
  double overlap = 0.0;             ///< per-edge overlap, fraction of full opening (0: critical centre)
  double dp_laminar_pa = 1.0e5;     ///< below this |dp| the edge flow turns laminar (smooths sqrt)
  int spool_order = 1;              ///< 0: ideal, 1: first order, 2: second order
  double spool_bandwidth_rad_s = 3000.0;  ///< 1/tau (order 1) or w_v (order 2)
  double spool_damping = 0.7;       ///< z_v (order 2 only)
  // Friction and end stops.
  double viscous_n_s_per_m = 2.0e4; ///< b (start value; calibrated)
  double coulomb_n = 100.0;         ///< Fc
  double coulomb_velocity_mps = 1.0e-3;  ///< v_s: tanh smoothing of sign(v)
  double stop_stiffness_n_per_m = 5.0e8;  ///< end-stop contact spring
  double stop_damping_n_s_per_m = 1.0e6;  ///< end-stop contact damper
};

/// Number of ODE states: x, v, p1, p2, x_v, x_v'.
inline constexpr int kCylinderStates = 6;

/// ODE state, SI: position m, velocity m/s, chamber pressures Pa (gauge),
/// spool position (fraction of full opening) and its rate (1/s).
struct CylinderState {
  double z[kCylinderStates];
};

/// The state derivative for valve-card voltage u_v (saturated to the
/// input limit). accel_out, if given, receives v' (m/s^2). Pure.
CylinderState cylinder_derivative(const CylinderParams& p, const CylinderState& s, double u_v,
                                  double* accel_out = nullptr);

/// Flow through one metering edge, m^3/s: kv * opening * sqrt(|dp|) with
/// the sign of dp, laminar (linear in dp) below dp_laminar_pa. Pure.
double edge_flow(double kv, double opening, double dp_pa, double dp_laminar_pa);

/// B-side valve coefficient (applies kv_ratio, default matched to A2/A1).
double kv_b(const CylinderParams& p);

}  // namespace aquaservo::plant_sim
