// Configuration refusal of gains whose nominal closed loop is not stable at
// 1 kHz (issue 8): the design code's closed-loop matrix, characteristic
// polynomial, Schur-Cohn test and eigenvalues, checked against (a) the
// poles the discrete design places, (b) the separation principle, (c) an
// independent time-domain simulation of the plant and controller on both
// sides of the Kp boundary.
#include <cmath>
#include <cstdio>
#include <initializer_list>

#include "aquaservo/core/controller.h"
#include "aquaservo/core/stability.h"
#include "aquaservo/plant_sim/plant.h"
#include "check.h"

using namespace aquaservo;
using core::ControllerConfig;

namespace {

// Largest Kp (V/m) in [lo, hi] whose nominal loop is stable, by bisection.
double boundary_kp(ControllerConfig c, double lo, double hi) {
  for (int i = 0; i < 60; ++i) {
    c.kp_v_per_m = static_cast<float>(0.5 * (lo + hi));
    (core::nominal_loop_stable(c) ? lo : hi) = 0.5 * (lo + hi);
  }
  return lo;
}

// Envelope growth of the linear loop: |r - x1| over ticks 4000..5000
// against ticks 0..1000 for a 1 um step (no saturation: Kp * 1 um << 10 V).
double envelope_ratio(ControllerConfig c) {
  c.setpoint_m = 0.280001f;
  core::Controller<double> ctrl(c, core::make_step_gains<double>(c));
  plant_sim::Plant plant(core::kNominalPlant, core::kControlPeriodS);
  plant.reset_at_rest(0.28);
  double early = 0.0, late = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double y = plant.position_m();
    const double e = std::fabs(0.280001 - y);
    if (k < 1000 && e > early) early = e;
    if (k >= 4000 && e > late) late = e;
    const auto cmd = ctrl.step({y, plant.state()(1, 0), plant.state()(2, 0)});
    plant.advance(cmd.valve_v);
  }
  return late / early;
}

}  // namespace

int main() {
  ControllerConfig c{};
  // Defaults accepted. (The sampled loop's slowest |z| is printed for
  // docs/supervisor.md; the continuous analysis of docs/design.md puts the
  // dominant pair at -43.9 rad/s, the sampled loop a little slower.)
  CHECK(core::validate_design(c) == core::ConfigError::kOk);
  const double rho = std::sqrt(core::spectral_radius_sq(c));
  std::printf("default loop: largest |z| %.6f = e^(%.2f rad/s * Ts)\n", rho, std::log(rho) / 1e-3);

  // (a) Discrete design, measured states, Kp -> 0: the placed poles
  // e^(-100 Ts), e^(-300 Ts) appear among the eigenvalues.
  {
    ControllerConfig d{};
    d.design = core::Design::kDiscrete;
    d.estimator = core::Estimator::kMeasured;
    d.kp_v_per_m = 1.0f;
    const auto roots = core::eig(core::closed_loop_matrix(d));
    bool f100 = false, f300 = false;
    for (const auto& e : roots.z) {
      if (std::fabs(e.im) < 1e-6 && std::fabs(e.re - std::exp(-0.1)) < 1e-4) f100 = true;
      if (std::fabs(e.im) < 1e-6 && std::fabs(e.re - std::exp(-0.3)) < 1e-4) f300 = true;
    }
    CHECK(f100 && f300);
  }

  // (b) Separation: the observer loop's slowest pole is the measured
  // loop's (observer poles are faster), over a range of Kp and both designs.
  for (int design = 0; design < 2; ++design)
    for (float kp : {100.0f, 2500.0f, 10000.0f, 20000.0f}) {
      ControllerConfig o{}, m{};
      o.design = m.design = static_cast<core::Design>(design);
      o.kp_v_per_m = m.kp_v_per_m = kp;
      m.estimator = core::Estimator::kMeasured;
      CHECK(test::near(core::spectral_radius_sq(o), core::spectral_radius_sq(m), 1e-9));
    }

  // Schur-Cohn agrees with the eigenvalues on a sweep of every estimator,
  // design and Kp (away from |z| = 1 itself).
  int agree = 0, total = 0;
  for (int est = 0; est < 3; ++est)
    for (int design = 0; design < 2; ++design)
      for (float kp = 100.0f; kp <= 30000.0f; kp += 700.0f) {
        ControllerConfig x{};
        x.estimator = static_cast<core::Estimator>(est);
        x.design = static_cast<core::Design>(design);
        x.kp_v_per_m = kp;
        const double r2 = core::spectral_radius_sq(x);
        if (std::fabs(r2 - 1.0) < 1e-6) continue;
        ++total;
        if (core::nominal_loop_stable(x) == (r2 < 1.0)) ++agree;
      }
  std::printf("Schur-Cohn vs eigenvalues: %d / %d agree\n", agree, total);
  CHECK(agree == total && total > 200);

  // (c) Kp boundary of the discrete design with the observer, inside
  // today's accepted range (30000 V/m): just below decays, just above grows
  // in an independent simulation; validate_design refuses above.
  ControllerConfig d{};
  d.design = core::Design::kDiscrete;
  const double kb = boundary_kp(d, 1000.0, 30000.0);
  std::printf("discrete design: Kp boundary %.1f V/m\n", kb);
  CHECK(kb > 20000.0 && kb < 30000.0);
  d.kp_v_per_m = static_cast<float>(0.97 * kb);
  CHECK(core::validate_design(d) == core::ConfigError::kOk);
  const double below = envelope_ratio(d);
  d.kp_v_per_m = static_cast<float>(1.03 * kb);
  CHECK(core::validate_design(d) == core::ConfigError::kUnstable);
  const double above = envelope_ratio(d);
  std::printf("envelope ratio at 0.97 Kp_b %.3g, at 1.03 Kp_b %.3g\n", below, above);
  CHECK(below < 0.5);
  CHECK(above > 2.0);
  d.kp_v_per_m = 30000.0f;
  CHECK(core::validate_design(d) == core::ConfigError::kUnstable);

  // The paper design: its boundary lies above today's 30000 V/m limit
  // (continuous Routh limit 37037 V/m; the sampled loop's is lower).
  ControllerConfig p{};
  const double kbp = boundary_kp(p, 1000.0, 37037.0);
  std::printf("paper design: Kp boundary %.1f V/m\n", kbp);
  CHECK(kbp > 30000.0 && kbp < 37037.0);
  p.kp_v_per_m = static_cast<float>(0.97 * kbp);
  CHECK(envelope_ratio(p) < 0.5);
  p.kp_v_per_m = static_cast<float>(1.03 * kbp);
  CHECK(envelope_ratio(p) > 2.0);

  // Section 6: the differentiator with p_f = 100 rad/s is unstable (the
  // paper's continuous analysis: eigenvalues 0.96 +- 207.59j); refused.
  ControllerConfig f{};
  f.estimator = core::Estimator::kDifferentiator;
  f.pf_rad_s = 100.0f;
  CHECK(core::validate_design(f) == core::ConfigError::kUnstable);
  f.pf_rad_s = 30.0f;
  CHECK(core::validate_design(f) == core::ConfigError::kOk);
  return test::finish("test_stability");
}
