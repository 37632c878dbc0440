// From the data sheets to the model: Kqa, wn, delta and the nonlinear
// cylinder of a physical axis (docs/nonlinear_model.md, "From data sheets
// to the model"; Merritt, Hydraulic Control Systems, ch. 5-6).
#include <cmath>
#include <cstdio>

#include "aquaservo/cli/numbers.h"
#include "aquaservo/plant_sim/physical_axis.h"

namespace aquaservo::plant_sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPaPerBar = 1.0e5;
constexpr double kM3PerSPerLPerMin = 1.0e-3 / 60.0;

DerivedPlant refused(DerivedPlant d, const std::string& why) {
  d.ok = false;
  d.error = why;
  return d;
}

double hydraulic_wn(double beta, double m, double a1, double a2, double v1, double v2) {
  return std::sqrt(beta / m * (a1 * a1 / v1 + a2 * a2 / v2));
}

}  // namespace

DerivedPlant derive_plant(const PhysicalAxis& a, double stroke_min_m, double stroke_max_m,
                          double input_limit_v) {
  DerivedPlant d;
  const double bore = a.bore_mm * 1e-3, rod = a.rod_mm * 1e-3;
  if (!(rod < bore)) return refused(d, "cylinder.rod_mm must be below cylinder.bore_mm");
  const double stroke = stroke_max_m - stroke_min_m;
  if (!(stroke > 0.0)) return refused(d, "stroke.max_m must exceed stroke.min_m");
  const double ps = a.supply_bar * kPaPerBar, pt = a.tank_bar * kPaPerBar;
  const double a2 = 0.25 * kPi * (bore * bore - rod * rod);
  const double a1 = a.double_rod ? a2 : 0.25 * kPi * bore * bore;
  // The balanced piston at rest with a matched valve (B-edge coefficient
  // K_v A2/A1, as the nonlinear plant's default): both directions leave
  // p1 = (ps + pt) A2 / (A1 + A2), and A1 p1 = A2 p2.
  const double p1 = (ps + pt) * a2 / (a1 + a2), p2 = p1 * a1 / a2;
  if (!(ps - p1 > 0.0 && p1 - pt > 0.0))
    return refused(d, "supply.tank_pressure_bar is too high for this area ratio: no flow at rest");
  // Rated flow Q_N at the rated total drop dp_N, two edges in series:
  // dp_N / 2 per edge, so per edge q = K_v x sqrt(dp) with K_v below.
  const double kv = a.rated_flow_l_per_min * kM3PerSPerLPerMin /
                    std::sqrt(0.5 * a.rated_drop_bar * kPaPerBar);
  d.cap_area_m2 = a1;
  d.rod_area_m2 = a2;
  d.kv_m3_per_s_sqrt_pa = kv;
  d.rest_p1_pa = p1;
  d.rest_p2_pa = p2;
  // No external load: extending, the P->A edge sees ps - p1; retracting,
  // A->T sees p1 - pt. Per volt of card input.
  d.kqa_extend = kv * std::sqrt(ps - p1) / (input_limit_v * a1);
  d.kqa_retract = kv * std::sqrt(p1 - pt) / (input_limit_v * a1);
  // omega_h^2 = beta/m (A1^2/V1 + A2^2/V2), V1 = V01 + A1 x, V2 = V02 +
  // A2 (L - x); its minimum where V2/V1 = (A2/A1)^(3/2).
  const double beta = a.bulk_modulus_bar * kPaPerBar, m = a.mass_kg;
  const double v01 = a.dead_volume_a_cm3 * 1e-6, v02 = a.dead_volume_b_cm3 * 1e-6;
  const double r = std::pow(a2 / a1, 1.5);
  const double x = std::fmin(stroke, std::fmax(0.0, (v02 + a2 * stroke - r * v01) / (a2 + r * a1)));
  const double v1 = v01 + a1 * x, v2 = v02 + a2 * (stroke - x);
  if (!(v1 > 0.0 && v2 > 0.0))
    return refused(d, "a chamber has no volume at the wn minimum: give cylinder.dead_volume_a_cm3/_b_cm3");
  d.wn_hydraulic_rad_s = hydraulic_wn(beta, m, a1, a2, v1, v2);
  d.wn_at_m = stroke_min_m + x;
  d.wn_mid_rad_s =
      hydraulic_wn(beta, m, a1, a2, v01 + a1 * 0.5 * stroke, v02 + a2 * 0.5 * stroke);
  // Damping: the load model (v, p1, p2) at x, with viscous friction b and
  // cross-piston leakage c_L (a critical-centre valve adds no flow-pressure
  // term at null). Its characteristic polynomial s^3 + c2 s^2 + c1 s + c0
  // has one slow real root (the chambers' common pressure, exactly 0 for
  // equal areas); deflated, the quadratic gives wn and delta.
  const double b = a.viscous_n_s_per_m;
  const double cl = a.leakage_l_per_min_per_bar * kM3PerSPerLPerMin / kPaPerBar;
  const double mm[3][3] = {{-b / m, a1 / m, -a2 / m},
                           {-beta * a1 / v1, -beta * cl / v1, beta * cl / v1},
                           {beta * a2 / v2, beta * cl / v2, -beta * cl / v2}};
  const double c2 = -(mm[0][0] + mm[1][1] + mm[2][2]);
  const double c1 = (mm[0][0] * mm[1][1] - mm[0][1] * mm[1][0]) +
                    (mm[0][0] * mm[2][2] - mm[0][2] * mm[2][0]) +
                    (mm[1][1] * mm[2][2] - mm[1][2] * mm[2][1]);
  const double det = mm[0][0] * (mm[1][1] * mm[2][2] - mm[1][2] * mm[2][1]) -
                     mm[0][1] * (mm[1][0] * mm[2][2] - mm[1][2] * mm[2][0]) +
                     mm[0][2] * (mm[1][0] * mm[2][1] - mm[1][1] * mm[2][0]);
  const double c0 = -det;
  double slow = -c0 / c1;  // Newton from the first-order estimate
  for (int i = 0; i < 30; ++i) {
    const double f = ((slow + c2) * slow + c1) * slow + c0;
    const double df = (3.0 * slow + 2.0 * c2) * slow + c1;
    if (df == 0.0) break;
    slow -= f / df;
  }
  const double q1 = c2 + slow, q0 = c1 + slow * q1;
  if (!(q0 > 0.0)) return refused(d, "the load model has no oscillatory mode (check mass and areas)");
  d.plant.kqa_mps_per_v = 0.5 * (d.kqa_extend + d.kqa_retract);
  d.plant.wn_rad_s = std::sqrt(q0);
  d.plant.delta = q1 / (2.0 * d.plant.wn_rad_s);
  d.delta_friction = b / (2.0 * m * d.plant.wn_rad_s);
  d.delta_leakage = d.plant.delta - d.delta_friction;

  CylinderParams& c = d.cylinder;
  c.stroke_m = stroke;
  c.piston_area_m2 = a1;
  c.annulus_area_m2 = a2;
  c.dead_volume_m3 = v01;
  c.dead_volume_b_m3 = v02;
  c.mass_kg = m;
  c.bulk_modulus_pa = beta;
  c.leak_m3_per_s_pa = cl;
  c.supply_pa = ps;
  c.tank_pa = pt;
  c.input_limit_v = input_limit_v;
  c.kv_m3_per_s_sqrt_pa = kv;
  c.kv_ratio = -1.0;
  c.viscous_n_s_per_m = b;
  c.coulomb_n = a.coulomb_n;
  d.ok = true;
  return d;
}

std::string describe_derivation(const PhysicalAxis& a, const DerivedPlant& d) {
  const auto n = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::string(buf);
  };
  std::string s = "# derived from the physical keys (docs/nonlinear_model.md):\n";
  s += "#   A1 = " + n(d.cap_area_m2 * 1e4) + " cm2, A2 = " + n(d.rod_area_m2 * 1e4) + " cm2" +
       (a.double_rod ? " (double rod: A1 = A2 = pi (D^2 - d^2) / 4)\n"
                     : " (A1 = pi D^2 / 4, A2 = pi (D^2 - d^2) / 4)\n");
  s += "#   K_v = Q_N / sqrt(dp_N / 2) = " + n(d.kv_m3_per_s_sqrt_pa) + " m3/(s sqrt(Pa)) per edge\n";
  s += "#   at rest p1 = (ps + pt) A2 / (A1 + A2) = " + n(d.rest_p1_pa / 1e5) + " bar, p2 = " +
       n(d.rest_p2_pa / 1e5) + " bar\n";
  s += "#   Kqa = (K_v sqrt(ps - p1) + K_v sqrt(p1 - pt)) / (2 * 10 V * A1) = " +
       n(d.plant.kqa_mps_per_v) + " m/(s V) (extend " + n(d.kqa_extend) + ", retract " +
       n(d.kqa_retract) + "; no external load)\n";
  s += "#   wn = min over the stroke of sqrt(beta/m (A1^2/V1 + A2^2/V2)) = " +
       n(d.wn_hydraulic_rad_s) + " rad/s at " + n(d.wn_at_m) + " m (mid-stroke " +
       n(d.wn_mid_rad_s) + "); with friction and leakage " + n(d.plant.wn_rad_s) + " rad/s\n";
  s += "#   delta at " + n(d.wn_at_m) + " m = " + n(d.plant.delta) + ": friction b/(2 m wn) " +
       n(d.delta_friction) + " + leakage " + n(d.delta_leakage) + "\n";
  return s;
}

}  // namespace aquaservo::plant_sim
