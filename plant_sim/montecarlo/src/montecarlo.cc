#include "aquaservo/plant_sim/montecarlo.h"

#include <algorithm>
#include <cmath>

#include "aquaservo/core/controller.h"
#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/run_metrics.h"
#include "aquaservo/plant_sim/sil_run.h"

namespace aquaservo::plant_sim {
namespace {

double uniform_in(const double (&r)[2], GaussianNoise& rng) {
  return r[0] + (r[1] - r[0]) * rng.uniform();
}

}  // namespace

CylinderParams draw_plant(const CylinderParams& base, const McRanges& r, GaussianNoise& rng) {
  CylinderParams p = base;
  p.bulk_modulus_pa = uniform_in(r.bulk_modulus_pa, rng);
  p.mass_kg = uniform_in(r.mass_kg, rng);
  p.supply_pa = uniform_in(r.supply_pa, rng);
  p.kv_m3_per_s_sqrt_pa = base.kv_m3_per_s_sqrt_pa * uniform_in(r.kv_scale, rng);
  p.viscous_n_s_per_m = base.viscous_n_s_per_m * uniform_in(r.viscous_scale, rng);
  p.coulomb_n = uniform_in(r.coulomb_n, rng);
  p.leak_m3_per_s_pa = uniform_in(r.leak_m3_per_s_pa, rng);
  p.spool_bandwidth_rad_s = uniform_in(r.spool_bandwidth_rad_s, rng);
  p.overlap = uniform_in(r.overlap, rng);
  p.dead_volume_m3 = base.dead_volume_m3 * uniform_in(r.dead_volume_scale, rng);
  return p;
}

double extend_retract_ratio(const CylinderParams& p) {
  return std::sqrt(p.piston_area_m2 / p.annulus_area_m2);
}

McResult run_plant(const CylinderParams& p, bool compensate, double integral_rad_s) {
  McResult out{};
  // The nominal parameter set: the paper's plant and gains; with the
  // direction compensation from the cylinder's areas (a datasheet value).
  params::ParamSet set{};
  if (compensate) set.valve_extend_retract_ratio = extend_retract_ratio(p);
  set.design_integral_rad_s = integral_rad_s;
  const Scenario scenarios[2] = {Scenario::kShort, Scenario::kLong};
  for (int i = 0; i < 2; ++i) {
    RunSpec spec;
    spec.scenario = scenarios[i];
    spec.plant = PlantKind::kNonlinear;
    spec.cylinder_given = true;
    spec.cylinder = p;
    spec.ticks = 1000;
    spec.axis = set;
    const Trace t = run_sil(spec);
    const RunMetrics s = run_metrics(spec, t);
    out.final_error_m[i] = s.final_error_m;
    // The controller's command before the direction compensation.
    const double ua = t.rows.back().u_v;
    const double r = set.valve_extend_retract_ratio;
    out.hold_v[i] = ua > 0.0 ? ua * 2.0 * r / (1.0 + r) : ua * 2.0 / (1.0 + r);
    out.residual_pp_m[i] = peak_to_peak(t, 0.7, 1.01);
    out.settled[i] = s.settled;
    // The settling row's own time (as the histograms' bins were drawn).
    out.settling_time_s[i] = s.settled ? t.rows[s.moves.back().settle_row].t_s : NAN;
    out.overshoot_pct[i] = s.moves.back().overshoot_pct;
  }
  return out;
}

std::vector<McResult> run_montecarlo(int n, std::uint64_t seed,
                                     const std::function<void(int, int)>& progress, bool compensate,
                                     double integral_rad_s) {
  const CylinderParams base = nonlinear_defaults();
  const McRanges ranges;
  GaussianNoise rng(seed);
  std::vector<McResult> results;
  results.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    results.push_back(run_plant(draw_plant(base, ranges, rng), compensate, integral_rad_s));
    if (progress) progress(i + 1, n);
  }
  return results;
}

double hold_error_per_volt() {
  // At rest y is constant and the plant's integrator needs u + d = 0; the
  // controller then has u = Kp e - K xh, and the observer, fed a constant
  // y and a constant u its model says must move the piston, settles at
  // xh = [y, 0, 0] + M u (K's position gain is 0: the plant's integrator
  // is kept). So e = (1 + K M) u / Kp. M from the firmware's observer,
  // iterated to its fixed point with y = 0, u = 1 V.
  const core::ControllerConfig cfg{};
  core::StepGains<double> g = core::make_step_gains<double>(cfg);
  g.observer.reset(0.0);
  core::Vec<double, 3> xh{};
  for (int k = 0; k < 20000; ++k) {
    xh = g.observer.correct(0.0);
    g.observer.predict(xh, 1.0);
  }
  const double km = g.k(0, 0) * xh(0, 0) + g.k(0, 1) * xh(1, 0) + g.k(0, 2) * xh(2, 0);
  return (1.0 + km) / g.kp_v_per_m;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(q / 100.0 * static_cast<double>(v.size()));
  const std::size_t idx = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  return v[std::min(idx, v.size() - 1)];
}

}  // namespace aquaservo::plant_sim
