// Plant identification end to end: the firmware's experiment in SIL, then
// the output-error fit. On the linear plant (nominal and off-nominal) the
// fit recovers Kqa, wn, delta within 1 % from 2 s with 5 um sensor noise,
// for several noise seeds; on the nonlinear plant it is compared with the
// mid-stroke linearisation; gains designed from the identified nonlinear
// plant are run on it.
#include <cmath>
#include <cstdio>

#include "aquaservo/params/design_check.h"
#include "aquaservo/params/param_set.h"
#include "aquaservo/plant_sim/identify_fit.h"
#include "aquaservo/plant_sim/identify_run.h"
#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/noise.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "check.h"

using namespace aquaservo;

namespace {

// The quick experiment for a friction-free plant: 2 s, 1 V PRBS, one
// bias level (docs/identification.md).
plant_sim::IdentRunSpec quick(plant_sim::IdentRunSpec spec) {
  spec.ident.amplitude_v = 1.0f;
  spec.ident.bias_v = 1.0f;
  spec.ident.bias_level_ratio = 1.0f;
  spec.ident.duration_ticks = 2000;
  return spec;
}

plant_sim::IdentFit identify_plant(plant_sim::IdentRunSpec spec, std::uint64_t seed,
                                   double max_travel_m = 0.02) {
  spec.converters.noise_std_m = 5e-6;
  spec.converters.seed = seed;
  ident::IdentState state{};
  const plant_sim::Trace t = plant_sim::run_identification(spec, &state);
  CHECK(state == ident::IdentState::kDone);
  CHECK(t.rows.size() == spec.ident.duration_ticks + 1u);  // one row per driven tick, and t = 0
  std::vector<double> y, u;
  double lo = 1.0, hi = 0.0;
  for (const plant_sim::TraceRow& r : t.rows) {
    y.push_back(r.y_m);
    u.push_back(r.u_v);
    lo = std::fmin(lo, r.x[0]);
    hi = std::fmax(hi, r.x[0]);
  }
  CHECK(lo > spec.ident.soft_min_m && hi < spec.ident.soft_max_m);
  CHECK(hi - lo < max_travel_m);  // a small experiment
  return plant_sim::identify(y, u, core::kControlPeriodS);
}

void check_within(const plant_sim::IdentFit& f, const core::PlantParams& truth, double rel) {
  CHECK(f.ok);
  CHECK_REL(f.plant.kqa_mps_per_v, truth.kqa_mps_per_v, rel);
  CHECK_REL(f.plant.wn_rad_s, truth.wn_rad_s, rel);
  CHECK_REL(f.plant.delta, truth.delta, rel);
}

void test_linear_plants() {
  // The default (friction-proof) experiment on the linear plant: 20 s;
  // no friction, no opening-dependent damping to find: still within 1 %.
  check_within(identify_plant({}, 3, 0.05), core::kNominalPlant, 0.01);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const plant_sim::IdentFit f = identify_plant(quick({}), seed);
    check_within(f, core::kNominalPlant, 0.01);
    // The stated 1-sigma is honest: the error is within 4 sigma.
    CHECK(std::fabs(f.plant.delta - 0.1) < 4.0 * f.std_dev.delta);
    CHECK(std::fabs(f.plant.wn_rad_s - 180.0) < 4.0 * f.std_dev.wn_rad_s);
    if (seed == 1)
      std::printf("linear, seed 1: Kqa %.6g +- %.2g, wn %.6g +- %.2g, delta %.6g +- %.2g\n",
                  f.plant.kqa_mps_per_v, f.std_dev.kqa_mps_per_v, f.plant.wn_rad_s,
                  f.std_dev.wn_rad_s, f.plant.delta, f.std_dev.delta);
  }
  // Plants the experiment was not tuned on: slow, fast, lightly and heavily damped.
  const plant_sim::PlantScales cases[] = {{1.5, 0.7, 3.0}, {0.6, 1.8, 0.3}, {2.0, 0.5, 0.5}};
  for (const plant_sim::PlantScales& s : cases) {
    plant_sim::IdentRunSpec spec;
    spec.scales = s;
    check_within(identify_plant(quick(spec), 9), plant_sim::scaled(core::kNominalPlant, s), 0.01);
  }
}

void test_nonlinear_plant() {
  plant_sim::IdentRunSpec spec;
  spec.plant = plant_sim::PlantKind::kNonlinear;
  const core::PlantParams lin = plant_sim::linearise_mid_stroke(plant_sim::nonlinear_defaults()).plant;
  plant_sim::IdentFit f;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    // The default experiment (20 s, two bias levels), 5 um noise; the
    // piston drifts out (the single-rod gain is higher extending) but
    // stays far inside the soft limits.
    f = identify_plant(spec, seed, 0.06);
    std::printf("nonlinear, seed %d: Kqa %.6g (%+.1f %%), wn %.6g (%+.1f %%), delta %.6g (%+.1f %% +- %.1f %%) "
                "against the mid-stroke linearisation; %zu segments, kappa %.4f /V\n",
                static_cast<int>(seed), f.plant.kqa_mps_per_v,
                100 * (f.plant.kqa_mps_per_v / lin.kqa_mps_per_v - 1), f.plant.wn_rad_s,
                100 * (f.plant.wn_rad_s / lin.wn_rad_s - 1), f.plant.delta,
                100 * (f.plant.delta / lin.delta - 1), 100 * f.std_dev.delta / lin.delta, f.segments,
                f.kappa_per_v);
    CHECK(f.ok);
    CHECK_REL(f.plant.kqa_mps_per_v, lin.kqa_mps_per_v, 0.10);
    CHECK_REL(f.plant.wn_rad_s, lin.wn_rad_s, 0.10);
    CHECK_REL(f.plant.delta, lin.delta, 0.10);
    // The two bias levels were seen and the opening's damping is positive
    // (a sharp-edged valve's flow-pressure coefficient grows with x_v).
    CHECK(f.segments >= 30 && f.kappa_per_v > 0.0);
    // The single-rod cylinder is faster extending: sqrt(A1/A2) = 1.21 unloaded.
    CHECK(f.kqa_extend > 1.1 * f.kqa_retract && f.kqa_extend < 1.3 * f.kqa_retract);
  }
  // The quick 2 s experiment reverses the piston at almost every PRBS bit
  // (no sliding segment: one linear model for the whole record) and meets
  // the valve at 1-2 V: its damping is far above the null's.
  {
    plant_sim::IdentRunSpec q = quick(spec);
    const plant_sim::IdentFit old = identify_plant(q, 1);
    CHECK(old.segments == 1 && old.plant.delta > 1.1 * lin.delta);
  }

  // Gains designed from the identified parameters, on the nonlinear plant,
  // against the linear plant with the nominal design: the parameter set
  // `aquasim identify --params-out` writes (plant keys and the measured
  // extend/retract gain ratio, which the loop compensates at its output).
  params::ParamSet set{};
  set.plant_kqa_m_per_s_per_v = f.plant.kqa_mps_per_v;
  set.plant_wn_rad_s = f.plant.wn_rad_s;
  set.plant_damping = f.plant.delta;
  set.valve_extend_retract_ratio = f.kqa_extend / f.kqa_retract;
  // Issue 18: Kp "auto" scales to the identified plant, 2500 x 0.01/Kqa x
  // wn/180 = 2544 V/m here (Kqa identified 1.8 % low), which lifts the short
  // step's overshoot from 1.93 % to 2.07 %, just outside the 2 % band
  // (settling 0.135 s). This check is issue 9's, with the paper's Kp.
  CHECK(std::fabs(params::check_design(set).resolved.kp_v_per_m -
                  2500.0 * 0.01 / set.plant_kqa_m_per_s_per_v * set.plant_wn_rad_s / 180.0) < 1e-9);
  set.design_kp_v_per_m = 2500.0;
  for (plant_sim::Scenario sc : {plant_sim::Scenario::kShort, plant_sim::Scenario::kLong}) {
    plant_sim::RunSpec lin_spec;
    lin_spec.scenario = sc;
    lin_spec.ticks = 1000;
    plant_sim::RunSpec nl_spec = lin_spec;
    nl_spec.plant = plant_sim::PlantKind::kNonlinear;
    nl_spec.axis = set;
    plant_sim::RunSpec raw_spec = nl_spec;  // the same gains, no direction compensation
    raw_spec.axis->valve_extend_retract_ratio = 1.0;
    const double start = plant_sim::targets(sc).start_m;
    const plant_sim::Summary a = plant_sim::summarize(plant_sim::run_sil(lin_spec), start);
    const plant_sim::Trace nt = plant_sim::run_sil(nl_spec);
    const plant_sim::Summary b = plant_sim::summarize(nt, start);
    const plant_sim::Summary raw = plant_sim::summarize(plant_sim::run_sil(raw_spec), start);
    const char* name = sc == plant_sim::Scenario::kShort ? "short" : "long";
    std::printf("%s step: linear plant %.3f s, nonlinear plant with the identified set %.3f s (%.2fx, "
                "overshoot %.2f %%); without the direction compensation %.3f s (%.2fx)\n",
                name, a.settling_time_s, b.settling_time_s, b.settling_time_s / a.settling_time_s,
                b.overshoot_pct, raw.settling_time_s, raw.settling_time_s / a.settling_time_s);
    CHECK(a.settled && b.settled);
    // Issue 9: within 1.5x of the linear plant's 2 % settling time.
    CHECK(b.settling_time_s <= 1.5 * a.settling_time_s);
    // No sustained oscillation: the last 0.3 s move less than 10 um.
    CHECK(plant_sim::peak_to_peak(nt, 0.7, 1.01) < 1e-5);
    // Still in the band at the end; the P outer loop leaves a standing
    // error (leakage and friction), well inside the short step's 0.1 mm.
    CHECK(std::fabs(b.final_error_m) < 5e-5);
    // The compensation is what closes the gap on the short step.
    if (sc == plant_sim::Scenario::kShort) CHECK(raw.settling_time_s > 1.5 * a.settling_time_s);
  }
}

// Attack: the corner of the Monte Carlo box the experiment likes least
// (300 N friction, 1 % valve overlap, 2.5x the leakage). Reference: the
// same cylinder's linearisation with the overlap set to 0 (an overlapped
// valve has no flow gain at the null). Measured (seed 1): Kqa -2.1 %,
// wn -0.1 %, delta +8.9 %; bound 15 % on delta (docs/identification.md).
void test_nonlinear_corner() {
  plant_sim::IdentRunSpec spec;
  spec.plant = plant_sim::PlantKind::kNonlinear;
  spec.cylinder_given = true;
  spec.cylinder = plant_sim::nonlinear_defaults();
  spec.cylinder.coulomb_n = 300.0;
  spec.cylinder.overlap = 0.01;
  spec.cylinder.leak_m3_per_s_pa = 5e-13;
  plant_sim::CylinderParams open = spec.cylinder;
  open.overlap = 0.0;
  const core::PlantParams lin = plant_sim::linearise_mid_stroke(open).plant;
  const plant_sim::IdentFit f = identify_plant(spec, 1, 0.06);
  std::printf("corner (300 N, 1 %% overlap, 5e-13 leakage): Kqa %+.1f %%, wn %+.1f %%, delta %+.1f %%; "
              "friction and overlap as valve volts %.3f\n",
              100 * (f.plant.kqa_mps_per_v / lin.kqa_mps_per_v - 1), 100 * (f.plant.wn_rad_s / lin.wn_rad_s - 1),
              100 * (f.plant.delta / lin.delta - 1), f.friction_offset_v);
  CHECK(f.ok);
  CHECK_REL(f.plant.kqa_mps_per_v, lin.kqa_mps_per_v, 0.10);
  CHECK_REL(f.plant.wn_rad_s, lin.wn_rad_s, 0.10);
  CHECK_REL(f.plant.delta, lin.delta, 0.15);
  // The segments' offsets hold the overlap (0.1 V per edge) and the friction.
  CHECK(f.friction_offset_v > 0.08 && f.friction_offset_v < 0.2);
}

// Root cause of the short step's slower settling: the single-rod area
// ratio. The same cylinder with the annulus made equal to the piston area
// (calibrated again to the paper's plant) settles within 1.5x.
void test_area_ratio_is_the_cause() {
  plant_sim::CylinderParams sym = plant_sim::CylinderParams{};
  sym.annulus_area_m2 = sym.piston_area_m2;
  sym = plant_sim::calibrate(sym, core::kNominalPlant);
  plant_sim::RunSpec spec;
  spec.scenario = plant_sim::Scenario::kShort;
  spec.ticks = 1000;
  const double lin = plant_sim::summarize(plant_sim::run_sil(spec), 0.275).settling_time_s;
  spec.plant = plant_sim::PlantKind::kNonlinear;
  spec.cylinder_given = true;
  spec.cylinder = sym;
  const double nl = plant_sim::summarize(plant_sim::run_sil(spec), 0.275).settling_time_s;
  std::printf("short step, equal areas (A2 = A1): %.3f s (%.2fx the linear plant's)\n", nl, nl / lin);
  CHECK(nl < 1.5 * lin);
}

}  // namespace

// A record with no plant in it: y and u independent white noise (a
// sensor read with the valve unplugged while a PRBS ran). It once fitted
// Kqa 2.1e-4 +- 4.8e-3 and wrote a plant `design` accepted; the fit must
// refuse it. Seeds 1..5, printed; the real experiment of the same length
// (quick(), 2 s) stays accepted with every 1-sigma far below the limit.
void test_noise_is_no_plant() {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    plant_sim::GaussianNoise ny(seed), nu(seed + 100);
    std::vector<double> y, u;
    for (int k = 0; k < 2001; ++k) {
      y.push_back(0.25 + 5e-6 * ny.normal());
      u.push_back(1.0 * nu.normal());
    }
    const plant_sim::IdentFit f = plant_sim::identify(y, u, core::kControlPeriodS);
    CHECK(!f.ok);
    CHECK(f.error.find("no plant in the data") != std::string::npos);
    std::printf("noise record, seed %llu: %s\n", static_cast<unsigned long long>(seed),
                f.ok ? "accepted (wrong)" : f.error.c_str());
  }
  const plant_sim::IdentFit real = identify_plant(quick({}), 1);
  CHECK(real.ok);
  CHECK(real.std_dev.delta / real.plant.delta < 0.1 * plant_sim::kMaxRelativeStdDev);
}

int main() {
  test_noise_is_no_plant();
  test_linear_plants();
  test_nonlinear_plant();
  test_nonlinear_corner();
  test_area_ratio_is_the_cause();
  return aquaservo::test::finish("test_identification");
}
