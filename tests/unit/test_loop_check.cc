// Issue 18: defaults relative to the plant (design_defaults.h), the valve
// stage (core/valve_model.h, plant_sim ValvePlant) and the host's design
// check with the valve and the 1-tick delay (plant_sim loop_check.h).
// Hand-computable cases first: the margins of a discrete integrator with
// one tick of delay, the valve's -90 deg at w_v, the separation principle
// for the closed-loop poles; then the verdicts the issue asks for.
#include <cmath>
#include <complex>
#include <cstdio>

#include "aquaservo/core/valve_model.h"
#include "aquaservo/params/design_defaults.h"
#include "aquaservo/plant_sim/loop_check.h"
#include "aquaservo/plant_sim/valve_plant.h"
#include "check.h"

using namespace aquaservo;
using cd = std::complex<double>;
using C = params::DesignCode;

namespace {

constexpr double kTs = core::kControlPeriodS;
constexpr double kPi = 3.14159265358979323846;

// L(z) = k Ts z^-1 / (z - 1). At z = e^(j theta):
// L = k Ts e^(-j (3 theta/2 + pi/2)) / (2 sin(theta/2)), so the phase is
// -180 deg at theta = pi/3 where |L| = k Ts (GM = 1 / (k Ts)); |L| = 1 at
// theta_c = 2 asin(k Ts / 2), PM = 90 deg - 1.5 theta_c.
void test_integrator_with_delay() {
  for (double k : {100.0, 300.0}) {
    const auto l = [k](double w) {
      const cd z = std::polar(1.0, w * kTs);
      return k * kTs / (z * (z - 1.0));
    };
    const plant_sim::LoopMargins m = plant_sim::sweep_margins(l, kTs);
    const double theta_c = 2.0 * std::asin(k * kTs / 2.0);
    CHECK(m.has_gain_margin && m.has_phase_margin);
    CHECK_REL(m.gain_margin, 1.0 / (k * kTs), 1e-9);
    CHECK_REL(m.phase_crossover_rad_s, kPi / (3.0 * kTs), 1e-9);
    CHECK_REL(m.gain_crossover_rad_s, theta_c / kTs, 1e-9);
    CHECK_NEAR(m.phase_margin_deg, 90.0 - 1.5 * theta_c * 180.0 / kPi, 1e-7);
    std::printf("integrator k = %g, 1 tick: GM %.6f (1/(k Ts) = %.6f), PM %.6f deg\n", k,
                m.gain_margin, 1.0 / (k * kTs), m.phase_margin_deg);
  }
}

// The valve stage: -90 deg and |G| = 1/(2 z_v) at w_v = 2 pi f exactly.
void test_valve_stage() {
  const core::ValveParams v = core::valve_of(100.0, 0.7);
  CHECK_REL(v.w_rad_s, 2.0 * kPi * 100.0, 1e-15);
  const auto a = core::valve_plant_matrix(core::kNominalPlant, v);
  const auto b = core::valve_plant_input(v);
  // x_v / u = w^2 / (s^2 + 2 z w s + w^2) from the matrix's own rows 3-4.
  const cd s(0.0, v.w_rad_s);
  const cd g = b(4, 0) / (s * s - a(4, 4) * s - a(4, 3));
  CHECK_NEAR(std::arg(g), -kPi / 2.0, 1e-12);
  CHECK_REL(std::abs(g), 1.0 / (2.0 * 0.7), 1e-12);
  // The cylinder is driven by x_v with the paper's B.
  CHECK(a(2, 3) == 324.0);
}

// ValvePlant's exact ZOH against RK4 on the 5-state ODE (1000 sub-steps
// per tick) for a 1 V step held 50 ms, and its steady speed Kqa x 1 V.
void test_valve_plant_zoh() {
  const core::ValveParams v = core::valve_of(20.0, 0.5);
  plant_sim::ValvePlant p(core::kNominalPlant, v, kTs);
  p.reset_at_rest(0.25);
  const auto a = core::valve_plant_matrix(core::kNominalPlant, v);
  const auto b = core::valve_plant_input(v);
  core::Vec<double, 5> x{};
  x(0, 0) = 0.25;
  const auto f = [&](const core::Vec<double, 5>& s) { return a * s + 1.0 * b; };
  const double h = kTs / 1000.0;
  double worst = 0.0;
  for (int k = 0; k < 50; ++k) {
    p.advance(1.0);
    for (int i = 0; i < 1000; ++i) {
      const auto k1 = f(x), k2 = f(x + (h / 2) * k1), k3 = f(x + (h / 2) * k2), k4 = f(x + h * k3);
      x = x + (h / 6) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    worst = std::max(worst, std::fabs(p.position_m() - x(0, 0)));
  }
  std::printf("valve plant ZOH vs RK4 over 50 ms: %.3g m\n", worst);
  CHECK(worst < 1e-12);
  for (int k = 0; k < 950; ++k) p.advance(1.0);
  CHECK_REL(p.state()(1, 0), 0.01, 1e-6);  // 1 s later: Kqa x 1 V
}

// The defaults: exactly the paper's numbers for its plant, ratios otherwise.
void test_defaults_relative() {
  const params::ResolvedDesign r = params::resolve_design(params::kDefaults, kTs);
  CHECK(r.kp_v_per_m == 2500.0 && !r.kp_given && r.scale == 1.0 && !r.scale_capped);
  CHECK(r.feedback_rad_s[0] == -100.0 && r.feedback_rad_s[1] == -300.0 && r.feedback_rad_s[2] == 0.0);
  CHECK(r.observer_rad_s[0] == -600.0 && r.observer_rad_s[1] == -700.0 && r.observer_rad_s[2] == -800.0);
  params::ParamSet p = params::kDefaults;
  p.plant_kqa_m_per_s_per_v = 0.005;
  p.plant_wn_rad_s = 60.0;
  p.plant_damping = 0.2;
  p.design_observer_pole2_rad_s = -150.0;  // given: kept
  const params::ResolvedDesign s = params::resolve_design(p, kTs);
  CHECK_REL(s.scale, 1.0 / 3.0, 1e-15);
  CHECK_REL(s.kp_v_per_m, 2500.0 * 2.0 / 3.0, 1e-14);  // Kp Kqa = 25 x (60/180) 1/s
  CHECK_REL(s.feedback_rad_s[0], -100.0 / 3.0, 1e-15);
  CHECK_REL(s.observer_rad_s[2], -800.0 / 3.0, 1e-15);
  CHECK(s.observer_rad_s[1] == -150.0 && s.observer_given[1] && !s.observer_given[0]);
  // Above wn = 565.5 rad/s the observer's fastest pole stays at 0.8 Nyquist.
  p.plant_wn_rad_s = 1000.0;
  const params::ResolvedDesign c = params::resolve_design(p, kTs);
  CHECK(c.scale_capped);
  CHECK_REL(c.observer_rad_s[2], -0.8 * kPi / kTs, 1e-14);
  CHECK_REL(c.scale, 0.8 * kPi / kTs / 800.0, 1e-14);
}

// With an ideal valve and no delay the whole loop's poles are the
// firmware's loop_z and observer_z (separation) plus the padding at 0.
void test_closed_loop_poles() {
  const params::DesignCheck d = params::check_design(params::kDefaults);
  const auto poles = plant_sim::closed_loop_poles(d, kTs);
  int matched = 0;
  for (const auto* roots : {&d.loop_z, &d.observer_z})
    for (const auto& r : roots->z) {
      double best = 1e300;
      for (const cd& p : poles) best = std::min(best, std::abs(p - cd(r.re, r.im)));
      CHECK(best < 1e-7);
      ++matched;
    }
  CHECK(matched == 6);
  // With the 1-tick delay the loop keeps GM/PM consistent with its poles:
  // scaling the plant by the gain margin puts a pole on the unit circle.
  const plant_sim::LoopPlant lp{core::valve_of(100.0, 0.7), 1};
  const plant_sim::LoopMargins m = plant_sim::loop_margins(d, kTs, lp);
  params::DesignCheck scaled = d;
  scaled.plant.kqa_mps_per_v *= m.gain_margin;  // the true plant only; the design keeps its tables
  double rmax = 0.0;
  for (const cd& p : plant_sim::closed_loop_poles(scaled, kTs, lp)) rmax = std::max(rmax, std::abs(p));
  std::printf("paper, 100 Hz valve, 1 tick: GM %.4f; radius at GM %.9f\n", m.gain_margin, rmax);
  CHECK_NEAR(rmax, 1.0, 1e-6);
}

params::ParamSet slow_plant() {
  params::ParamSet p = params::kDefaults;
  p.plant_kqa_m_per_s_per_v = 0.005;
  p.plant_wn_rad_s = 60.0;
  p.plant_damping = 0.2;
  p.sensor_noise_std_m = 5e-6;
  return p;
}

plant_sim::LoopVerdict judge(const params::ParamSet& p) {
  const plant_sim::LoopVerdict v = plant_sim::judge_loop(p, params::check_design(p), kTs);
  std::printf("  verdict: %s\n", v.reason.c_str());
  return v;
}

// The numbers.
void test_verdicts() {
  // The paper's actuator with the defaults: accepted; GM 4.27 dB, PM 51.9 deg.
  const auto paper = judge(params::kDefaults);
  CHECK(paper.ok());
  CHECK_NEAR(20.0 * std::log10(paper.margins.gain_margin), 4.27, 0.01);
  CHECK_NEAR(paper.margins.phase_margin_deg, 51.9, 0.1);
  // ... the textbook 6 dB refuses it (docs/design.md: why 4 dB).
  params::ParamSet six = params::kDefaults;
  six.check_min_gain_margin_db = 6.0;
  CHECK(judge(six).code == C::kGainMargin);
  // Kqa 0.005, wn 60, delta 0.2 with the paper's poles and Kp forced:
  // the firmware refuses its -1.53 rad/s pole.
  params::ParamSet forced = slow_plant();
  forced.design_kp_v_per_m = 2500.0;
  forced.design_feedback_pole1_rad_s = -100.0;
  forced.design_feedback_pole2_rad_s = -300.0;
  forced.design_feedback_pole3_rad_s = 0.0;
  forced.design_observer_pole1_rad_s = -600.0;
  forced.design_observer_pole2_rad_s = -700.0;
  forced.design_observer_pole3_rad_s = -800.0;
  const params::DesignCheck fc = params::check_design(forced);
  CHECK(fc.code == C::kDominantTooSlow);
  CHECK_NEAR(-std::log(fc.slowest_z_norm2) / (2.0 * kTs), 1.531, 0.001);
  // With the limit off, its valve noise at 5 um is refused: 22.05 V rms
  // (22.5 V without the delay, aquasim design's ideal-loop figure).
  forced.check_min_dominant_per_wn = 0.0;
  const auto fn = judge(forced);
  CHECK(fn.code == C::kValveNoise);
  CHECK_NEAR(fn.valve_noise_v_rms, 22.05, 0.05);
  // The same plant with the defaults: accepted, 0.19 V rms of noise.
  const auto slow = judge(slow_plant());
  CHECK(slow.ok());
  CHECK(slow.valve_noise_v_rms < 0.2);
  CHECK(slow.slowest_decay_rad_s > 0.2 * 60.0);
  // A 5 Hz valve on the paper's actuator: refused (GM 1.7 dB).
  params::ParamSet v5 = params::kDefaults;
  v5.valve_bandwidth_hz = 5.0;
  const auto r5 = judge(v5);
  CHECK(r5.code == C::kGainMargin);
  CHECK(20.0 * std::log10(r5.margins.gain_margin) < 2.0);
  // 50 Hz: PM 29 deg at 238 rad/s, refused; 100 Hz and 200 Hz accepted.
  params::ParamSet v = params::kDefaults;
  v.valve_bandwidth_hz = 50.0;
  CHECK(judge(v).code == C::kPhaseMargin);
  for (double f : {100.0, 200.0}) {
    v.valve_bandwidth_hz = f;
    const auto r = judge(v);
    CHECK(r.ok() && r.margins.phase_margin_deg > 50.0);
  }
  // The paper's observer poles at 10 um: 1.40 V rms > 10 % of 10 V.
  params::ParamSet noisy = params::kDefaults;
  noisy.sensor_noise_std_m = 10e-6;
  const auto rn = judge(noisy);
  CHECK(rn.code == C::kValveNoise);
  CHECK_NEAR(rn.valve_noise_v_rms, 1.40, 0.01);
  // Section 6's p_f = 100 rad/s loop is unstable already in the firmware check.
  params::ParamSet diff = params::kDefaults;
  diff.design_estimator = 2;
  diff.design_differentiator_bandwidth_rad_s = 100.0;
  CHECK(judge(diff).code == C::kDifferentiatorUnstable);
  // The ideal-valve loop the firmware accepts, unstable with a 2 Hz valve.
  params::ParamSet v2 = params::kDefaults;
  v2.valve_bandwidth_hz = 2.0;
  CHECK(judge(v2).code == C::kValveLoopUnstable);
}

}  // namespace

int main() {
  test_integrator_with_delay();
  test_valve_stage();
  test_valve_plant_zoh();
  test_defaults_relative();
  test_closed_loop_poles();
  test_verdicts();
  return aquaservo::test::finish("test_loop_check");
}
