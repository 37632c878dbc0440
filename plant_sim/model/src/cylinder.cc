#include "aquaservo/plant_sim/cylinder.h"

#include <algorithm>
#include <cmath>

namespace aquaservo::plant_sim {

double edge_flow(double kv, double opening, double dp_pa, double dp_laminar_pa) {
  // dp / (dp^2 + dp_l^2)^(1/4): sign(dp) sqrt|dp| for |dp| >> dp_l, and
  // dp / sqrt(dp_l) (laminar, finite slope) near zero, so the chamber
  // equations stay Lipschitz for a fixed-step integrator.
  const double r = std::sqrt(std::sqrt(dp_pa * dp_pa + dp_laminar_pa * dp_laminar_pa));
  return kv * opening * dp_pa / r;
}

double kv_b(const CylinderParams& p) {
  const double ratio = p.kv_ratio < 0.0 ? p.annulus_area_m2 / p.piston_area_m2 : p.kv_ratio;
  return p.kv_m3_per_s_sqrt_pa * ratio;
}

CylinderState cylinder_derivative(const CylinderParams& p, const CylinderState& s, double u_v,
                                  double* accel_out) {
  const double x = s.z[0], v = s.z[1], p1 = s.z[2], p2 = s.z[3];
  const double cmd = std::clamp(u_v, -p.input_limit_v, p.input_limit_v) / p.input_limit_v;
  CylinderState d{};

  // Spool: the valve opening the metering edges see.
  double xv = cmd;
  if (p.spool_order == 1) {
    xv = s.z[4];
    d.z[4] = p.spool_bandwidth_rad_s * (cmd - xv);
  } else if (p.spool_order == 2) {
    xv = s.z[4];
    const double w = p.spool_bandwidth_rad_s;
    d.z[4] = s.z[5];
    d.z[5] = w * w * (cmd - xv) - 2.0 * p.spool_damping * w * s.z[5];
  }
  xv = std::clamp(xv, -1.0, 1.0);

  // Four metering edges; each opens once the spool passes its overlap.
  const double open_pos = std::max(xv - p.overlap, 0.0);   // P->A and B->T
  const double open_neg = std::max(-xv - p.overlap, 0.0);  // A->T and P->B
  const double kva = p.kv_m3_per_s_sqrt_pa, kvb = kv_b(p), dl = p.dp_laminar_pa;
  const double q1 = edge_flow(kva, open_pos, p.supply_pa - p1, dl) -
                    edge_flow(kva, open_neg, p1 - p.tank_pa, dl);
  const double q2 = edge_flow(kvb, open_neg, p.supply_pa - p2, dl) -
                    edge_flow(kvb, open_pos, p2 - p.tank_pa, dl);
  const double q_leak = p.leak_m3_per_s_pa * (p1 - p2);

  // Chamber volumes never below the dead volume, even in an end stop.
  const double xc = std::clamp(x, 0.0, p.stroke_m);
  const double v1 = p.dead_volume_m3 + p.piston_area_m2 * xc;
  const double v02 = p.dead_volume_b_m3 >= 0.0 ? p.dead_volume_b_m3 : p.dead_volume_m3;
  const double v2 = v02 + p.annulus_area_m2 * (p.stroke_m - xc);
  d.z[2] = p.bulk_modulus_pa / v1 * (q1 - p.piston_area_m2 * v - q_leak);
  d.z[3] = p.bulk_modulus_pa / v2 * (q2 + p.annulus_area_m2 * v + q_leak);

  // End stops: a stiff spring-damper that only pushes back.
  double f_stop = 0.0;
  if (x < 0.0) f_stop = std::max(-p.stop_stiffness_n_per_m * x - p.stop_damping_n_s_per_m * v, 0.0);
  if (x > p.stroke_m)
    f_stop = std::min(-p.stop_stiffness_n_per_m * (x - p.stroke_m) - p.stop_damping_n_s_per_m * v,
                      0.0);
  const double f_friction =
      p.viscous_n_s_per_m * v + p.coulomb_n * std::tanh(v / p.coulomb_velocity_mps);
  const double a = (p.piston_area_m2 * p1 - p.annulus_area_m2 * p2 - f_friction + f_stop) /
                   p.mass_kg;
  d.z[0] = v;
  d.z[1] = a;
  if (accel_out != nullptr) *accel_out = a;
  return d;
}

}  // namespace aquaservo::plant_sim
