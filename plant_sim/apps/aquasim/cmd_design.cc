// `aquasim design`: runs the firmware's design check (check_design, the
// same constexpr code the target runs) on a parameter set and prints every
// matrix and gain, the closed-loop poles (continuous and discrete), the
// noise gain and the stability margins, which of Kp and the poles are the
// plant-relative defaults, and the host's design check (loop_check.h: the
// loop with the valve and the 1-tick delay). A design that cannot work is
// refused with the reason (one line on stderr, exit 2) after the report.
// It also prints both observer gains the firmware can run (the paper's
// poles and the Kalman gain for the sensor given by the shared sensor
// flags): L, error poles in z and s, core::noise_gain, and the Kalman
// design (R, P, S, iterations, residual).
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "aquaservo/core/kalman.h"
#include "aquaservo/core/noise_gain.h"
#include "aquaservo/params/design_check.h"
#include "aquaservo/loop/fixed_step.h"
#include "fixed_report.h"
#include "aquaservo/plant_sim/analysis.h"
#include "aquaservo/plant_sim/loop_check.h"
#include "aquaservo/plant_sim/loop_margins.h"
#include "commands.h"
#include "design_report.h"

namespace aquaservo::aquasim {

using namespace cli;
namespace {

using Poles = std::vector<std::complex<double>>;

// The shortest text of v (cli::shortest) for a printf "%s": the JSON
// prints each number as typed, not as "%.17g" (0.29999999999999999 for
// 0.3). A ring of strings, so one printf may take up to 64 of them.
const char* num(double v) {
  static std::string ring[64];
  static std::size_t next = 0;
  std::string& s = ring[next++ % 64];
  s = shortest(v);
  return s.c_str();
}

template <std::size_t N>
Poles to_poles(const core::Roots<N>& r) {
  Poles p;
  for (const auto& z : r.z) p.emplace_back(z.re, z.im);
  std::sort(p.begin(), p.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return p;
}

// Equivalent continuous poles s = ln(z) / Ts of discrete ones.
Poles to_s(const Poles& z, double ts) {
  Poles s;
  for (const auto& v : z) s.push_back(std::log(v) / ts);
  return s;
}

template <std::size_t R, std::size_t C>
std::string json_matrix(const core::Mat<double, R, C>& m, bool flat) {
  std::string s = "[";
  char buf[40];
  for (std::size_t r = 0; r < R; ++r) {
    if (!flat) s += r ? ", [" : "[";
    for (std::size_t c = 0; c < C; ++c) {
      std::snprintf(buf, sizeof buf, "%s", num(m(r, c)));
      s += (c || (flat && r) ? ", " : "") + std::string(buf);
    }
    if (!flat) s += "]";
  }
  return s + "]";
}

std::string json_poles(const Poles& p) {
  std::string s = "[";
  char buf[80];
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s[%s, %s]", i ? ", " : "", num(p[i].real()), num(p[i].imag()));
    s += buf;
  }
  return s + "]";
}

template <std::size_t R, std::size_t C>
void print_matrix(const char* name, const core::Mat<double, R, C>& m) {
  std::printf("%s =\n", name);
  for (std::size_t r = 0; r < R; ++r) {
    for (std::size_t c = 0; c < C; ++c) std::printf(" %16.10g", m(r, c));
    std::printf("\n");
  }
}

void print_poles(const std::string& name, const Poles& p) {
  std::printf("%s:", name.c_str());
  for (const auto& z : p) std::printf("  %.6g%+.6gj", z.real(), z.imag());
  std::printf("\n");
}

double max_abs(const Poles& p) {
  double m = 0.0;
  for (const auto& z : p) m = std::max(m, std::abs(z));
  return m;
}

// One observer gain's figures: error poles in z and s, closed-loop noise gain
// (core::noise_gain, with the gains the checked loop applies).
struct EstimatorFigures {
  core::Vec<double, 3> l;
  Poles z, s;
  core::NoiseGain noise;
};

EstimatorFigures figures(const core::DesignTables& d, const core::Mat<double, 1, 3>& k,
                         const core::Vec<double, 3>& l, double kp, double ts) {
  EstimatorFigures f{l, plant_sim::eigenvalues(d.phi - l * (d.c * d.phi)), {}, {}};
  f.s = to_s(f.z, ts);
  f.noise = core::noise_gain(d.phi, d.gamma, k, kp, l);
  return f;
}

std::string json_figures(const EstimatorFigures& f) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "\"noise_gain_rms_v_per_m\": %s, \"noise_gain_peak_v_per_m\": %s",
                num(f.noise.rms_v_per_m), num(f.noise.peak_v_per_m));
  return "{\"L\": " + json_matrix(f.l, true) + ", \"poles_z\": " + json_poles(f.z) +
         ", \"poles_s\": " + json_poles(f.s) + ", " + buf + "}";
}

void print_figures(const char* name, const EstimatorFigures& f, const char* fbk) {
  std::printf("%s: L = [%.10g, %.10g, %.10g]\n", name, f.l(0, 0), f.l(1, 0), f.l(2, 0));
  print_poles("  eig(Phi - L C Phi) [z]", f.z);
  print_poles("  in s (ln z / Ts) [rad/s]", f.s);
  std::printf("  noise gain (core::noise_gain), %s K, Kp: %.4g V/m rms (%.3g V at 5 um), "
              "peak %.4g V/m per m of bounded error\n",
              fbk, f.noise.rms_v_per_m, f.noise.rms_v_per_m * 5e-6, f.noise.peak_v_per_m);
}


// --arithmetic fixed: the compile-time envelope, and this set's design with
// its pole-placement and its Kalman observer gain.
std::array<FixedDesign, 3> fixed_designs_of(core::ControllerConfig c, const core::DesignTables& d,
                                            const core::KalmanGain& kg, double kp) {
  c.observer_gain = core::ObserverGain::kPoles;
  c.kp_v_per_m = static_cast<float>(kp);
  core::StepGains<double> g = core::make_step_gains<double>(c, d);
  const core::FixedBounds poles = core::fixed_bounds(g, loop::fixed_inputs(kp));
  g.observer.l = kg.l;
  const core::FixedBounds kalman = core::fixed_bounds(g, loop::fixed_inputs(kp));
  return {FixedDesign{"compiled-in envelope (static_assert)", loop::kNominalFixedBounds},
          FixedDesign{"this design, pole-placement observer", poles},
          FixedDesign{"this design, Kalman observer for the sensor", kalman}};
}

}  // namespace

Command design_command(DesignOptions& o) {
  std::vector<Flag> flags = {
      params_flag(o.params),
      option("--json", o.json, "print JSON instead of text"),
      choice("--arithmetic", o.arithmetic, {"float", "fixed", "double"},
             "fixed: also report each step signal's bound and headroom in the fixed-point format"),
      field_flag("--kp", "V_PER_M", "design.kp_v_per_m", o.params, "outer-loop position gain Kp"),
      field_flag("--pf", "RAD_S", "design.differentiator_bandwidth_rad_s", o.params,
                 "differentiator filter pole (section 6)"),
      field_flag("--design", "", "design.feedback", o.params,
                 "gains: the paper's continuous K, or the discrete pole placement Kd"),
      field_flag("--estimator", "", "design.estimator", o.params,
                 "state estimate the checked loop uses"),
      number("--wn-scale", "S", "x wn", o.wn_scale, 0.5, 2.0,
             "design for a natural frequency this multiple of the set's plant.wn_rad_s"),
      number("--kqa-scale", "S", "x Kqa", o.kqa_scale, 0.5, 2.0,
             "design for a velocity gain this multiple of the set's plant.kqa_m_per_s_per_v"),
      number("--delta-scale", "S", "x delta", o.delta_scale, 0.1, 10.0,
             "design for a damping ratio this multiple of the set's plant.damping"),
  };
  for (Flag& f : sensor_flags(o.conv, o.cfg, o.sensor)) flags.push_back(std::move(f));
  return {"aquasim design",
          "designs and checks the controller for a parameter set (the firmware's own design code): "
          "every matrix and gain, closed-loop poles (continuous and discrete), noise gain, "
          "stability margins, and both observer gains (poles, Kalman for the given sensor); "
          "refuses a design that cannot work at 1 kHz (exit 2)",
          std::move(flags),
          "The field flags override the --params file whatever their order. A refused design prints\n"
     "its report, then one line 'design refused: <reason>' on stderr, exit 2."};
}

int cmd_design(int argc, char** argv) {
  DesignOptions o;
  if (!parse(design_command(o), argc, argv)) return 0;
  // design prints both observers: the Kalman one always, for the given sensor.
  o.cfg.observer_gain = core::ObserverGain::kKalman;
  finish_sensor_options(o.sensor);
  const bool json = o.json;
  params::ParamSet set = o.params.resolve();
  set.plant_wn_rad_s *= o.wn_scale;
  set.plant_kqa_m_per_s_per_v *= o.kqa_scale;
  set.plant_damping *= o.delta_scale;
  const double ts = core::kControlPeriodS;
  const params::DesignCheck chk = params::check_design(set, ts);
  if (chk.code == params::DesignCode::kInvalidSet)
    throw UsageError(std::string(params::kFields[chk.param.field].key) + ": " +
                     params::describe(chk.param.code) + " (after --wn-scale/--kqa-scale/--delta-scale)");
  if (chk.code == params::DesignCode::kPoleBeyondNyquist)
    throw UsageError(std::string("design refused: ") + params::describe(chk.code));

  const core::DesignTables& d = chk.tables;
  const params::ResolvedDesign& rd = chk.resolved;
  const double kp = rd.kp_v_per_m;
  const double pf = set.design_differentiator_bandwidth_rad_s;
  const Poles cl_k = plant_sim::eigenvalues(d.a - d.b * d.k);
  const Poles cl_kp = to_poles(chk.loop_s);
  const Poles cl_obs = to_poles(chk.observer_s);
  const Poles z_kd = plant_sim::eigenvalues(d.phi - d.gamma * d.kd);
  const Poles z_k = plant_sim::eigenvalues(d.phi - d.gamma * d.k);
  const Poles z_loop = to_poles(chk.loop_z);
  const Poles z_obs = to_poles(chk.observer_z);
  const Poles z_diff = to_poles(chk.differentiator_z);
  const Poles filter = plant_sim::eigenvalues(plant_sim::filter_loop_matrix(d, pf));
  const bool ok = chk.ok();
  plant_sim::LoopMargins margins{};
  plant_sim::NoiseGain noise{};
  if (ok) {
    margins = plant_sim::loop_margins(chk, ts);
    noise = plant_sim::noise_gain(chk, ts);
  }
  // The verdict: the firmware's check, then the loop with the valve and the
  // 1-tick delay (margins, noise, dominant pole).
  const plant_sim::LoopVerdict verdict = plant_sim::judge_loop(set, chk, ts);
  const char* est = params::kEstimatorNames[set.design_estimator];
  const char* fbk = params::kFeedbackNames[set.design_feedback];
  const double b = 1.0 - core::filter_pole(pf, ts);
  // The Kalman gain for the sensor of the shared flags, on this set's plant.
  const core::KalmanGain kg = core::design_kalman(d.a, d.b, d.phi, core::kalman_noise(o.cfg), ts);
  if (!kg.ok) throw RunError("the Kalman design did not converge for this sensor");
  const EstimatorFigures paper_obs = figures(d, chk.k_used, d.ld, kp, ts);
  const EstimatorFigures kalman_obs = figures(d, chk.k_used, kg.l, kp, ts);
  const bool fixed = o.arithmetic == plant_sim::Arithmetic::kFixed;
  const std::array<FixedDesign, 3> fixed_designs = fixed_designs_of(chk.config, d, kg, kp);

  if (json) {
    std::printf("{\n");
    std::printf("  \"Ts\": %s,\n", num(ts));
    std::printf("  \"plant\": {\"kqa_m_per_s_per_v\": %s, \"wn_rad_s\": %s, \"damping\": %s},\n",
                num(set.plant_kqa_m_per_s_per_v), num(set.plant_wn_rad_s), num(set.plant_damping));
    std::printf("  \"A\": %s,\n  \"B\": %s,\n  \"C\": %s,\n", json_matrix(d.a, false).c_str(),
                json_matrix(d.b, true).c_str(), json_matrix(d.c, true).c_str());
    std::printf("  \"ctrb\": %s,\n  \"phiA\": %s,\n  \"K\": %s,\n", json_matrix(d.ctrb, false).c_str(),
                json_matrix(d.phi_a, false).c_str(), json_matrix(d.k, true).c_str());
    std::printf("  \"obsv\": %s,\n  \"Ke\": %s,\n", json_matrix(d.obsv, false).c_str(),
                json_matrix(d.ke, true).c_str());
    std::printf("  \"Phi\": %s,\n  \"Gamma\": %s,\n", json_matrix(d.phi, false).c_str(),
                json_matrix(d.gamma, true).c_str());
    std::printf("  \"Kd\": %s,\n  \"Ld\": %s,\n", json_matrix(d.kd, true).c_str(),
                json_matrix(d.ld, true).c_str());
    std::printf("  \"design\": \"%s\",\n  \"estimator\": \"%s\",\n  \"K_used\": %s,\n", fbk, est,
                json_matrix(chk.k_used, true).c_str());
    std::printf("  \"kp_v_per_m\": %s,\n", num(kp));
    std::printf("  \"differentiator_b\": %s,\n  \"differentiator_gain_per_s\": %s,\n", num(b), num(b / ts));
    std::printf("  \"closed_loop_poles\": {\"state_feedback\": %s, \"state_feedback_with_kp\": %s, "
                "\"observer\": %s, \"discrete_feedback_z\": %s, \"discrete_paper_k_z\": %s, "
                "\"discrete_observer_z\": %s, \"discrete_loop_z\": %s, \"discrete_differentiator_loop_z\": %s},\n",
                json_poles(cl_k).c_str(), json_poles(cl_kp).c_str(), json_poles(cl_obs).c_str(),
                json_poles(z_kd).c_str(), json_poles(z_k).c_str(), json_poles(z_obs).c_str(),
                json_poles(z_loop).c_str(), json_poles(z_diff).c_str());
    if (ok) {
      std::printf("  \"noise_gain\": {\"valve_v_per_m\": %s, \"position_m_per_m\": %s},\n",
                  num(noise.valve_v_per_m), num(noise.position_m_per_m));
      std::printf("  \"margins\": {\"gain_margin\": %s, \"gain_margin_db\": %s, "
                  "\"phase_crossover_rad_s\": %s, \"phase_margin_deg\": %s, "
                  "\"gain_crossover_rad_s\": %s},\n",
                  num(margins.has_gain_margin ? margins.gain_margin : -1.0),
                  num(margins.has_gain_margin ? 20.0 * std::log10(margins.gain_margin) : -1.0),
                  num(margins.phase_crossover_rad_s), num(margins.phase_margin_deg),
                  num(margins.gain_crossover_rad_s));
    }
    std::printf("  \"defaults\": {\"scale\": %s, \"scale_capped\": %s, \"kp_given\": %s, "
                "\"feedback_given\": [%s, %s, %s], \"observer_given\": [%s, %s, %s], "
                "\"observer_poles_rad_s\": [%s, %s, %s]},\n",
                num(rd.scale), rd.scale_capped ? "true" : "false", rd.kp_given ? "true" : "false",
                rd.feedback_given[0] ? "true" : "false", rd.feedback_given[1] ? "true" : "false",
                rd.feedback_given[2] ? "true" : "false", rd.observer_given[0] ? "true" : "false",
                rd.observer_given[1] ? "true" : "false", rd.observer_given[2] ? "true" : "false",
                num(rd.observer_rad_s[0]), num(rd.observer_rad_s[1]), num(rd.observer_rad_s[2]));
    std::printf("  \"check\": {\"valve_bandwidth_hz\": %s, \"valve_damping\": %s, "
                "\"delay_ticks\": %d, \"largest_z\": %s, \"slowest_decay_rad_s\": %s, "
                "\"gain_margin_db\": %s, \"phase_margin_deg\": %s, "
                "\"valve_noise_v_rms\": %s},\n",
                num(set.valve_bandwidth_hz), num(set.valve_damping), verdict.plant.delay_ticks,
                num(verdict.largest_z), num(verdict.slowest_decay_rad_s),
                num(verdict.margins.has_gain_margin ? 20.0 * std::log10(verdict.margins.gain_margin) : -1.0),
                num(verdict.margins.phase_margin_deg), num(verdict.valve_noise_v_rms));
    std::printf("  \"verdict\": \"%s\",\n", verdict.reason.c_str());
    std::printf("  \"pf\": %s,\n  \"filter_loop_eigenvalues\": %s,\n", num(pf),
                json_poles(filter).c_str());
    std::printf("  \"observer_poles\": %s,\n", json_figures(paper_obs).c_str());
    std::printf("  \"observer_kalman\": %s,\n", json_figures(kalman_obs).c_str());
    std::printf("  \"kalman_design\": {\"sigma_m\": %s, \"q_m\": %s, \"R_m2\": %s, "
                "\"disturbance_v_rt_hz\": %s, \"P\": %s, \"Qd\": %s, \"S_m2\": %s, "
                "\"iterations\": %d, \"residual\": %.3g}%s\n}\n",
                num(o.cfg.design_noise_std_m), num(o.cfg.design_resolution_m),
                num(kg.r_m2), num(o.cfg.disturbance_v_rt_hz), json_matrix(kg.p, false).c_str(),
                json_matrix(kg.qd, false).c_str(), num(kg.s_m2), kg.iterations, kg.residual,
                fixed ? (",\n  \"fixed_point\": " + json_fixed_report(fixed_designs.data(), 3)).c_str() : "");
  } else {
    std::printf("Plant: Kqa = %g m/(s V), wn = %g rad/s, delta = %g; Ts = %g s\n",
                set.plant_kqa_m_per_s_per_v, set.plant_wn_rad_s, set.plant_damping, ts);
    std::printf("Design: %s feedback, poles %g, %g, %g rad/s; %s estimator; Kp = %g V/m\n", fbk,
                rd.feedback_rad_s[0], rd.feedback_rad_s[1], rd.feedback_rad_s[2], est, kp);
    print_given(rd);
    print_matrix("A (eq. 3)", d.a);
    print_matrix("B (eq. 3)", d.b);
    print_matrix("C", d.c);
    print_matrix("controllability M (eq. 4)", d.ctrb);
    char name[160];
    std::snprintf(name, sizeof name, "phi(A) for poles %g, %g, %g (eq. 8)", rd.feedback_rad_s[0],
                  rd.feedback_rad_s[1], rd.feedback_rad_s[2]);
    print_matrix(name, d.phi_a);
    print_matrix("K (eq. 9)", d.k);
    print_matrix("observability O (eq. 13)", d.obsv);
    std::snprintf(name, sizeof name, "Ke for poles %g, %g, %g (eq. 14)", rd.observer_rad_s[0],
                  rd.observer_rad_s[1], rd.observer_rad_s[2]);
    print_matrix(name, d.ke);
    print_matrix("Phi = e^(A Ts)", d.phi);
    print_matrix("Gamma", d.gamma);
    print_matrix("Kd (discrete feedback, poles e^(mu Ts))", d.kd);
    print_matrix("Ld (current-form observer, poles e^(mu Ts))", d.ld);
    std::printf("Gains the loop applies: K = [%.10g, %.10g, %.10g] (%s), Kp = %g V/m, "
                "differentiator b = %.10g, b/Ts = %.10g 1/s, valve limit %g V, sign %+g\n",
                chk.k_used(0, 0), chk.k_used(0, 1), chk.k_used(0, 2), fbk, kp, b, b / ts,
                set.valve_supply_limit_v, set.valve_sign);
    print_poles("eig(A - B K)", cl_k);
    char with_kp[64];
    std::snprintf(with_kp, sizeof with_kp, "eig(A - B (K + Kp C)), Kp = %g V/m", kp);
    print_poles(with_kp, cl_kp);
    print_poles("eig(A - Ke C)", cl_obs);
    print_poles("eig(Phi - Gamma Kd) [z]", z_kd);
    print_poles("eig(Phi - Gamma K), paper K sampled [z]", z_k);
    print_poles("eig(Phi - Ld C Phi) [z]", z_obs);
    print_poles(std::string("discrete loop eig(Phi - Gamma (K + Kp C)), ") + fbk + " K [z]", z_loop);
    print_poles("  as s = ln(z)/Ts [rad/s]", to_s(z_loop, ts));
    print_poles("  observer error as s = ln(z)/Ts [rad/s]", to_s(z_obs, ts));
    print_poles("discrete loop with the filtered differentiator [z]", z_diff);
    std::printf("largest |z|: loop %.6f, observer %.6f, differentiator loop %.6f\n", max_abs(z_loop),
                max_abs(z_obs), max_abs(z_diff));
    std::printf("section 6, p_f = %g rad/s, u = -K [x1 x4 x5]:\n", pf);
    print_poles("  eigenvalues", filter);
    if (ok) {
      std::printf("noise gain (%s): %.6g V rms per m rms of position noise, piston %.6g m rms per m rms",
                  est, noise.valve_v_per_m, noise.position_m_per_m);
      if (set.sensor_noise_std_m > 0)
        std::printf("; at sensor.noise_std_m = %g m: %.4g V rms", set.sensor_noise_std_m,
                    noise.valve_v_per_m * set.sensor_noise_std_m);
      std::printf("\n");
      if (margins.has_gain_margin)
        std::printf("gain margin (design model: ideal valve, no delay): %.4g (%.2f dB) at %.5g rad/s\n", margins.gain_margin,
                    20.0 * std::log10(margins.gain_margin), margins.phase_crossover_rad_s);
      else
        std::printf("gain margin (design model): none below Nyquist (no -180 deg crossing with |L| < 1)\n");
      if (margins.has_phase_margin)
        std::printf("phase margin (design model): %.2f deg at %.5g rad/s\n", margins.phase_margin_deg,
                    margins.gain_crossover_rad_s);
      else
        std::printf("phase margin (design model): no gain crossover below Nyquist\n");
    }
    std::printf("Kalman design: sigma = %g m, q = %g m, R = sigma^2 + q^2/12 = %.6g m^2, "
                "disturbance %g V/sqrt(Hz); %d doubling steps, residual %.2g\n",
                static_cast<double>(o.cfg.design_noise_std_m), static_cast<double>(o.cfg.design_resolution_m),
                kg.r_m2, static_cast<double>(o.cfg.disturbance_v_rt_hz), kg.iterations, kg.residual);
    print_matrix("  P (a-priori covariance)", kg.p);
    std::printf("  innovation variance S = %.6g m^2 (std %.4g m)\n", kg.s_m2, std::sqrt(kg.s_m2));
    // core::noise_gain (time domain, impulse response) of each observer; for
    // the paper's poles its rms agrees with the frequency-domain figure above.
    print_figures("observer gain, poles (paper)", paper_obs, fbk);
    print_figures("observer gain, kalman", kalman_obs, fbk);
    print_check(verdict, set);
    std::printf("verdict: %s\n", verdict.reason.c_str());
    if (fixed) print_fixed_report(fixed_designs.data(), 3);
  }
  if (!verdict.ok()) throw UsageError("design refused: " + verdict.reason);
  return 0;
}

}  // namespace aquaservo::aquasim
