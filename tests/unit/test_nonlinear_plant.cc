// The nonlinear cylinder: edge flows, the mid-stroke linearisation against
// the paper's plant and against the closed-form hydraulic formulas, the
// small-signal response against the linear model, end stops, and the RK4
// integrator's error against a 10x finer step.
#include <cmath>
#include <cstdio>
#include <initializer_list>

#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/nonlinear_plant.h"
#include "aquaservo/plant_sim/plant.h"
#include "check.h"

using namespace aquaservo;
using plant_sim::CylinderParams;

namespace {

// q = Kv o sqrt(|dp|) sign(dp) away from the laminar region, odd in dp.
void test_edge_flow() {
  const double kv = 8e-8, dl = 1e5;
  for (double dp : {2e6, 8e6, 14e6}) {
    CHECK_REL(plant_sim::edge_flow(kv, 0.5, dp, dl), kv * 0.5 * std::sqrt(dp), 1e-3);  // dp >= 20 dp_l
    CHECK_NEAR(plant_sim::edge_flow(kv, 0.5, -dp, dl), -plant_sim::edge_flow(kv, 0.5, dp, dl), 0.0);
  }
  // Laminar near zero: slope Kv o / sqrt(dp_l), finite.
  CHECK_REL(plant_sim::edge_flow(kv, 1.0, 10.0, dl), kv * 10.0 / std::sqrt(dl), 1e-6);
  CHECK_NEAR(plant_sim::edge_flow(kv, 0.0, 5e6, dl), 0.0, 0.0);
}

// Leak-free, ideal spool: the linearisation is exactly third order, with
// the asymmetric cylinder's wn^2 = beta (A1^2/V1 + A2^2/V2) / m,
// delta = b / (2 m wn) and, per valve side, the velocity gain
// (A1 Kq1 / V1 + A2 Kq2 / V2) / (A1^2/V1 + A2^2/V2) (Kq the edges' flow
// gains at the operating pressures); Kqa is the mean of the two sides.
void test_closed_form_linearisation() {
  CylinderParams p;
  p.leak_m3_per_s_pa = 0.0;
  p.spool_order = 0;
  bool ok = false;
  p = plant_sim::calibrate(p, core::kNominalPlant, &ok);
  CHECK(ok);
  const plant_sim::LinearFit f = plant_sim::linearise_mid_stroke(p);
  CHECK(f.ok);
  CHECK_NEAR(f.max_rel_error, 0.0, 1e-6);  // a third-order model fits exactly
  const double a1 = p.piston_area_m2, a2 = p.annulus_area_m2, x = 0.5 * p.stroke_m;
  const double v1 = p.dead_volume_m3 + a1 * x, v2 = p.dead_volume_m3 + a2 * (p.stroke_m - x);
  const double stiff = a1 * a1 / v1 + a2 * a2 / v2;
  const double wn = std::sqrt(p.bulk_modulus_pa * stiff / p.mass_kg);
  CHECK_REL(f.plant.wn_rad_s, wn, 1e-6);
  // 1e-4: the edges are evaluated 1e-5 of full opening off centre (tiny Kc).
  CHECK_REL(f.plant.delta, p.viscous_n_s_per_m / (2.0 * p.mass_kg * wn), 1e-4);
  // Matched valve, pt = 0: slow motion either way leaves p1 = ps A2 / (A1 + A2).
  const double p1 = f.eq.state.z[2], p2 = f.eq.state.z[3];
  CHECK_REL(p1, p.supply_pa * a2 / (a1 + a2), 1e-3);  // laminar smoothing: < 0.1 %
  CHECK_REL(a1 * p1, a2 * p2, 1e-12);
  auto g = [&](double dp) { return plant_sim::edge_flow(1.0, 1.0, dp, p.dp_laminar_pa); };
  const double kva = p.kv_m3_per_s_sqrt_pa, kvb = plant_sim::kv_b(p);
  const double ext = (a1 * kva * g(p.supply_pa - p1) / v1 + a2 * kvb * g(p2) / v2) / stiff;
  const double ret = (a1 * kva * g(p1) / v1 + a2 * kvb * g(p.supply_pa - p2) / v2) / stiff;
  CHECK_REL(f.plant.kqa_mps_per_v, 0.5 * (ext + ret) / p.input_limit_v, 1e-5);
  // And that is the paper's plant.
  CHECK_REL(f.plant.kqa_mps_per_v, 0.01, 1e-8);
  CHECK_REL(f.plant.wn_rad_s, 180.0, 1e-8);
  CHECK_REL(f.plant.delta, 0.1, 1e-8);
}

// The documented defaults (leakage, first-order spool): the fitted
// third-order model is the paper's; the operating point is balanced and
// drifts only by the leakage.
void test_default_linearisation() {
  const CylinderParams p = plant_sim::nonlinear_defaults();
  const plant_sim::LinearFit f = plant_sim::linearise_mid_stroke(p);
  CHECK(f.ok);
  CHECK_REL(f.plant.kqa_mps_per_v, 0.01, 1e-8);
  CHECK_REL(f.plant.wn_rad_s, 180.0, 1e-8);
  CHECK_REL(f.plant.delta, 0.1, 1e-8);
  std::printf("defaults: V0 = %.4g m^3, Kv = %.4g m^3/(s sqrt(Pa)), b = %.4g N s/m; "
              "fit error %.3f over 5..300 rad/s; p1 = %.4g Pa, p2 = %.4g Pa\n",
              p.dead_volume_m3, p.kv_m3_per_s_sqrt_pa, p.viscous_n_s_per_m, f.max_rel_error,
              f.eq.state.z[2], f.eq.state.z[3]);
  // The spool lag is what a third-order model cannot hold: a bounded,
  // stated misfit.
  CHECK(f.max_rel_error < 0.15);
  const plant_sim::CylinderState d = plant_sim::cylinder_derivative(p, f.eq.state, 0.0);
  CHECK_NEAR(d.z[0], 0.0, 0.0);
  CHECK_NEAR(d.z[1], 0.0, 1e-9);
  const double leak = p.leak_m3_per_s_pa * (f.eq.state.z[2] - f.eq.state.z[3]);
  const double v1 = p.dead_volume_m3 + p.piston_area_m2 * 0.5 * p.stroke_m;
  CHECK_REL(d.z[2], -p.bulk_modulus_pa / v1 * leak, 1e-9);
}

// Every spool model calibrates to the paper's plant; the second-order
// spool at 3000 rad/s, zeta 0.7, fits the third-order model within 20 %,
// and RK4 with 10 sub-steps stays within 0.1 um of 100 sub-steps.
void test_spool_orders() {
  for (int order = 0; order <= 2; ++order) {
    CylinderParams p;
    p.spool_order = order;
    bool ok = false;
    p = plant_sim::calibrate(p, core::kNominalPlant, &ok);
    CHECK(ok);
    const plant_sim::LinearFit f = plant_sim::linearise_mid_stroke(p);
    CHECK_REL(f.plant.wn_rad_s, 180.0, 1e-8);
    CHECK(f.max_rel_error < 0.2);
    plant_sim::NonlinearPlant coarse(p, core::kControlPeriodS), fine(p, core::kControlPeriodS, 100);
    double worst = 0.0;
    for (int k = 0; k < 500; ++k) {
      const double u = (k / 9) % 2 == 0 ? 2.0 : -2.0;
      coarse.advance(u);
      fine.advance(u);
      worst = std::fmax(worst, std::fabs(coarse.position_m() - fine.position_m()));
    }
    std::printf("spool order %d: fit error %.3f, RK4 10 vs 100 sub-steps |dx| <= %.3g m\n", order,
                f.max_rel_error, worst);
    CHECK(worst < 1e-7);  // a +-2 V square wave: the harshest drive (60 nm for order 2)
  }
}

// Small signal in the time domain, an independent check of the fit: from
// the operating point (leak-free, no Coulomb term), +-0.5 V give steady
// speeds whose mean is Kqa u and whose ratio is the unloaded single-rod
// law v_out / v_in = sqrt(A1 / A2) (Merritt), and positions that follow
// the linear model within 10 % of the travel.
void test_small_signal_step() {
  CylinderParams q = plant_sim::nonlinear_defaults();
  q.coulomb_n = 0.0;
  q.leak_m3_per_s_pa = 0.0;
  const plant_sim::LinearFit f = plant_sim::linearise_mid_stroke(q);
  plant_sim::NonlinearPlant out(q, core::kControlPeriodS), in(q, core::kControlPeriodS);
  out.set_ode_state(f.eq.state, 0.0);
  in.set_ode_state(f.eq.state, 0.0);
  plant_sim::Plant lin(f.plant, core::kControlPeriodS);
  lin.reset_at_rest(f.eq.state.z[0]);
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    out.advance(0.5);
    in.advance(-0.5);
    lin.advance(0.5);
    const double mean = 0.5 * (out.position_m() - in.position_m());
    worst = std::fmax(worst, std::fabs(f.eq.state.z[0] + mean - lin.position_m()));
  }
  const double travel = lin.position_m() - f.eq.state.z[0];
  CHECK(travel > 1e-3);
  CHECK(worst < 0.1 * travel);
  const double v_out = out.state()(1, 0), v_in = -in.state()(1, 0);
  CHECK_REL(0.5 * (v_out + v_in), f.plant.kqa_mps_per_v * 0.5, 0.03);
  CHECK_REL(v_out / v_in, std::sqrt(q.piston_area_m2 / q.annulus_area_m2), 0.03);
}

// Both directions at 30 % opening with friction and leakage: speeds in the
// single-rod ratio within 10 %, mean Kqa u within 10 %; then full opening
// into the end stops, which hold the piston within 1 mm of the stroke.
void test_directions_and_stops() {
  const CylinderParams p = plant_sim::nonlinear_defaults();
  plant_sim::NonlinearPlant out(p, core::kControlPeriodS), in(p, core::kControlPeriodS);
  out.reset_at_rest(0.25);
  in.reset_at_rest(0.25);
  for (int k = 0; k < 200; ++k) {
    out.advance(3.0);
    in.advance(-3.0);
  }
  const double v_out = out.state()(1, 0), v_in = in.state()(1, 0);
  CHECK(v_out > 0.0 && v_in < 0.0);
  CHECK_REL(v_out / -v_in, std::sqrt(p.piston_area_m2 / p.annulus_area_m2), 0.1);
  CHECK_REL(0.5 * (v_out - v_in), 0.01 * 3.0, 0.1);  // Kqa u at 30 % opening
  for (int k = 0; k < 10000; ++k) {
    out.advance(10.0);
    in.advance(-10.0);
  }
  CHECK(out.position_m() <= p.stroke_m + 1e-3 && out.position_m() > p.stroke_m - 1e-3);
  CHECK(in.position_m() >= -1e-3 && in.position_m() < 1e-3);
  CHECK_NEAR(out.state()(1, 0), 0.0, 1e-4);
  CHECK_NEAR(in.state()(1, 0), 0.0, 1e-4);
}

// RK4 with the default 10 sub-steps per period against 100 sub-steps, on
// a drive that excites the resonance, the spool, both directions and the
// Coulomb term: the stated error bound of docs/nonlinear_model.md.
void test_integrator_error() {
  const CylinderParams p = plant_sim::nonlinear_defaults();
  plant_sim::NonlinearPlant coarse(p, core::kControlPeriodS);
  plant_sim::NonlinearPlant fine(p, core::kControlPeriodS, 10 * plant_sim::kDefaultNonlinearSubsteps);
  coarse.reset_at_rest(0.25);
  fine.reset_at_rest(0.25);
  double worst_x = 0.0, worst_v = 0.0, worst_p = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * core::kControlPeriodS;
    const double u = 3.0 * std::sin(2 * M_PI * 5.0 * t) + ((k / 7) % 2 == 0 ? 1.0 : -1.0);
    coarse.advance(u);
    fine.advance(u);
    worst_x = std::fmax(worst_x, std::fabs(coarse.position_m() - fine.position_m()));
    worst_v = std::fmax(worst_v, std::fabs(coarse.state()(1, 0) - fine.state()(1, 0)));
    worst_p = std::fmax(worst_p, std::fabs(coarse.ode_state().z[2] - fine.ode_state().z[2]));
  }
  std::printf("RK4 10 vs 100 sub-steps over 2 s: |dx| <= %.3g m, |dv| <= %.3g m/s, |dp1| <= %.3g Pa\n",
              worst_x, worst_v, worst_p);
  CHECK(worst_x < 3e-8);
  CHECK(worst_v < 1e-6);
  CHECK(worst_p < 1e2);
}

}  // namespace

int main() {
  test_edge_flow();
  test_closed_form_linearisation();
  test_default_linearisation();
  test_spool_orders();
  test_small_signal_step();
  test_directions_and_stops();
  test_integrator_error();
  return aquaservo::test::finish("test_nonlinear_plant");
}
