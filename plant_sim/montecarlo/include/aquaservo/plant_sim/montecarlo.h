// Monte Carlo over nonlinear plants: cylinder parameters drawn from stated
// ranges around the calibrated defaults (seeded), each plant run through
// the short and the long step with the firmware's nominal design, and the
// settling statistics. Host-only.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "aquaservo/plant_sim/cylinder.h"
#include "aquaservo/plant_sim/noise.h"

namespace aquaservo::plant_sim {

/// The ranges the draw uses (uniform; the table in docs/results.md).
struct McRanges {
  double bulk_modulus_pa[2] = {1.0e9, 2.2e9};  ///< entrained air and hoses lower beta
  double mass_kg[2] = {600.0, 1100.0};
  double supply_pa[2] = {10.0e6, 16.0e6};
  double kv_scale[2] = {0.8, 1.2};             ///< x the calibrated Kv
  double viscous_scale[2] = {0.5, 1.5};        ///< x the calibrated b
  double coulomb_n[2] = {0.0, 300.0};
  double leak_m3_per_s_pa[2] = {0.0, 5.0e-13};
  double spool_bandwidth_rad_s[2] = {1500.0, 5000.0};
  double overlap[2] = {0.0, 0.01};             ///< fraction of full opening
  double dead_volume_scale[2] = {0.5, 2.0};    ///< x the calibrated dead volume
};

/// One plant drawn from ranges around base (the calibrated defaults).
CylinderParams draw_plant(const CylinderParams& base, const McRanges& r, GaussianNoise& rng);

/// Outcome of one plant.
struct McResult {
  bool settled[2];            ///< short, long: in the 2 % band to the end of 1 s
  double settling_time_s[2];  ///< 2 % settling time (valid when settled)
  double overshoot_pct[2];
  double final_error_m[2];    ///< r - x1 at 1 s
  double residual_pp_m[2];    ///< peak-to-peak of x1 over the last 0.3 s (sustained oscillation)
  double hold_v[2];           ///< controller's command at 1 s (before the direction compensation), V
};

/// Flow-gain ratio extending / retracting of an unloaded single-rod
/// cylinder with a matched valve: sqrt(A1 / A2), from the areas alone.
double extend_retract_ratio(const CylinderParams& p);

/// Runs the short and the long step (1 s each, observer, paper design) on
/// p; compensate: the loop's direction compensation set to
/// extend_retract_ratio(p) (valve.extend_retract_ratio), else off;
/// integral_rad_s: the loop's optional integral action
/// (design.integral_rad_s; 0, the default, off).
McResult run_plant(const CylinderParams& p, bool compensate = true, double integral_rad_s = 0.0);

/// Runs n plants from seed; progress(i, n) is called after each plant
/// (may be empty). Returns one result per plant, in draw order.
std::vector<McResult> run_montecarlo(int n, std::uint64_t seed,
                                     const std::function<void(int, int)>& progress = {},
                                     bool compensate = true, double integral_rad_s = 0.0);

/// Steady position error r - y per volt of the command a plant needs to
/// stand still (valve overlap, internal leakage), m/V, for the nominal
/// design (paper K, observer, Kp): the P outer loop has no integral action.
double hold_error_per_volt();

/// Nearest-rank percentile q in [0, 100] of v (sorted copy); NaN if empty.
double percentile(std::vector<double> v, double q);

}  // namespace aquaservo::plant_sim
