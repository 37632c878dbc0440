// `aquasim design`: prints every matrix of the design, computed by the same
// constexpr routines that build the firmware's tables.
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "aquaservo/core/config.h"
#include "aquaservo/core/controller.h"
#include "aquaservo/core/gains.h"
#include "aquaservo/core/kalman.h"
#include "aquaservo/core/noise_gain.h"
#include "aquaservo/plant_sim/analysis.h"
#include "aquaservo/cli/cli.h"
#include "commands.h"

namespace aquaservo::aquasim {

using namespace cli;
namespace {

using Poles = std::vector<std::complex<double>>;

template <std::size_t R, std::size_t C>
std::string json_matrix(const core::Mat<double, R, C>& m, bool flat) {
  std::string s = "[";
  char buf[40];
  for (std::size_t r = 0; r < R; ++r) {
    if (!flat) s += r ? ", [" : "[";
    for (std::size_t c = 0; c < C; ++c) {
      std::snprintf(buf, sizeof buf, "%.17g", m(r, c));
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
    std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g]", i ? ", " : "", p[i].real(), p[i].imag());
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

void print_poles(const char* name, const Poles& p) {
  std::printf("%s:", name);
  for (const auto& z : p) std::printf("  %.6g%+.6gj", z.real(), z.imag());
  std::printf("\n");
}

// One observer gain's figures: error poles in z and s, closed-loop noise gain.
struct EstimatorFigures {
  core::Vec<double, 3> l;
  Poles z, s;
  core::NoiseGain noise;
};

EstimatorFigures figures(const core::DesignTables& d, const core::Vec<double, 3>& l, double kp) {
  EstimatorFigures f{l, plant_sim::eigenvalues(d.phi - l * (d.c * d.phi)), {}, {}};
  for (const auto& z : f.z) f.s.push_back(std::log(z) / core::kControlPeriodS);
  f.noise = core::noise_gain(d.phi, d.gamma, d.k, kp, l);
  return f;
}

std::string json_figures(const EstimatorFigures& f) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "\"noise_gain_rms_v_per_m\": %.17g, \"noise_gain_peak_v_per_m\": %.17g",
                f.noise.rms_v_per_m, f.noise.peak_v_per_m);
  return "{\"L\": " + json_matrix(f.l, true) + ", \"poles_z\": " + json_poles(f.z) +
         ", \"poles_s\": " + json_poles(f.s) + ", " + buf + "}";
}

void print_figures(const char* name, const EstimatorFigures& f) {
  std::printf("%s: L = [%.10g, %.10g, %.10g]\n", name, f.l(0, 0), f.l(1, 0), f.l(2, 0));
  print_poles("  eig(Phi - L C Phi) [z]", f.z);
  print_poles("  in s (ln z / Ts) [rad/s]", f.s);
  std::printf("  noise gain, paper K, Kp: %.4g V/m rms (%.3g V at 5 um), peak %.4g V/m per m of bounded error\n",
              f.noise.rms_v_per_m, f.noise.rms_v_per_m * 5e-6, f.noise.peak_v_per_m);
}

}  // namespace

Command design_command(DesignOptions& o) {
  using L = core::ConfigLimits;
  std::vector<Flag> flags = {
      option("--json", o.json, "print JSON instead of text"),
      number("--pf", "RAD_S", "rad/s", o.pf_rad_s, L::kMinPfRadS, L::kMaxPfRadS,
             "differentiator filter pole for the section-6 eigenvalues"),
  };
  for (Flag& f : sensor_flags(o.conv, o.cfg, o.sensor)) flags.push_back(std::move(f));
  return {"aquasim design",
          "prints every matrix and pole set of the design (sections 3-6), as the firmware's tables "
          "compute them, and both observer gains (poles, Kalman for the given sensor)",
          std::move(flags), ""};
}

int cmd_design(int argc, char** argv) {
  DesignOptions o;
  if (!parse(design_command(o), argc, argv)) return 0;
  // design prints both observers: the Kalman one always, for the given sensor.
  o.cfg.observer_gain = core::ObserverGain::kKalman;
  finish_sensor_options(o.sensor);
  const bool json = o.json;
  const double pf = o.pf_rad_s;
  const core::ControllerConfig defaults{};
  const core::DesignTables& d = core::kDesign;
  const double kp = static_cast<double>(defaults.kp_v_per_m);
  const Poles cl_k = plant_sim::eigenvalues(d.a - d.b * d.k);
  const Poles cl_kp = plant_sim::eigenvalues(plant_sim::state_loop_matrix(d, kp));
  const Poles cl_obs = plant_sim::eigenvalues(d.a - d.ke * d.c);
  const Poles z_kd = plant_sim::eigenvalues(d.phi - d.gamma * d.kd);
  const Poles z_k = plant_sim::eigenvalues(d.phi - d.gamma * d.k);
  const Poles z_obs = plant_sim::eigenvalues(d.phi - d.ld * (d.c * d.phi));
  const Poles filter = plant_sim::eigenvalues(plant_sim::filter_loop_matrix(d, pf));
  const core::KalmanGain kg = core::design_kalman(d.a, d.b, d.phi, core::kalman_noise(o.cfg),
                                                  core::kControlPeriodS);
  if (!kg.ok) throw RunError("the Kalman design did not converge for this sensor");
  const EstimatorFigures paper_obs = figures(d, d.ld, kp);
  const EstimatorFigures kalman_obs = figures(d, kg.l, kp);

  if (json) {
    std::printf("{\n");
    std::printf("  \"Ts\": %.17g,\n", core::kControlPeriodS);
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
    std::printf("  \"kp_v_per_m\": %.17g,\n", kp);
    std::printf("  \"closed_loop_poles\": {\"state_feedback\": %s, \"state_feedback_with_kp\": %s, "
                "\"observer\": %s, \"discrete_feedback_z\": %s, \"discrete_paper_k_z\": %s, \"discrete_observer_z\": %s},\n",
                json_poles(cl_k).c_str(), json_poles(cl_kp).c_str(), json_poles(cl_obs).c_str(),
                json_poles(z_kd).c_str(), json_poles(z_k).c_str(), json_poles(z_obs).c_str());
    std::printf("  \"pf\": %.17g,\n  \"filter_loop_eigenvalues\": %s,\n", pf,
                json_poles(filter).c_str());
    std::printf("  \"observer_poles\": %s,\n", json_figures(paper_obs).c_str());
    std::printf("  \"observer_kalman\": %s,\n", json_figures(kalman_obs).c_str());
    std::printf("  \"kalman_design\": {\"sigma_m\": %.17g, \"q_m\": %.17g, \"R_m2\": %.17g, "
                "\"disturbance_v_rt_hz\": %.17g, \"P\": %s, \"Qd\": %s, \"S_m2\": %.17g, "
                "\"iterations\": %d, \"residual\": %.3g}\n}\n",
                static_cast<double>(o.cfg.design_noise_std_m), static_cast<double>(o.cfg.design_resolution_m),
                kg.r_m2, static_cast<double>(o.cfg.disturbance_v_rt_hz), json_matrix(kg.p, false).c_str(),
                json_matrix(kg.qd, false).c_str(), kg.s_m2, kg.iterations, kg.residual);
    return 0;
  }
  std::printf("Plant: Kqa = %g m/(s V), wn = %g rad/s, delta = %g; Ts = %g s\n",
              core::kNominalPlant.kqa_mps_per_v, core::kNominalPlant.wn_rad_s,
              core::kNominalPlant.delta, core::kControlPeriodS);
  print_matrix("A (eq. 3)", d.a);
  print_matrix("B (eq. 3)", d.b);
  print_matrix("C", d.c);
  print_matrix("controllability M (eq. 4)", d.ctrb);
  print_matrix("phi(A) for poles -100, -300, 0 (eq. 8)", d.phi_a);
  print_matrix("K (eq. 9)", d.k);
  print_matrix("observability O (eq. 13)", d.obsv);
  print_matrix("Ke for poles -600, -700, -800 (eq. 14)", d.ke);
  print_matrix("Phi = e^(A Ts)", d.phi);
  print_matrix("Gamma", d.gamma);
  print_matrix("Kd (discrete feedback, poles e^(mu Ts))", d.kd);
  print_matrix("Ld (current-form observer, poles e^(mu Ts))", d.ld);
  print_poles("eig(A - B K)", cl_k);
  char with_kp[64];
  std::snprintf(with_kp, sizeof with_kp, "eig(A - B (K + Kp C)), Kp = %g V/m", kp);
  print_poles(with_kp, cl_kp);
  print_poles("eig(A - Ke C)", cl_obs);
  print_poles("eig(Phi - Gamma Kd) [z]", z_kd);
  print_poles("eig(Phi - Gamma K), paper K sampled [z]", z_k);
  print_poles("eig(Phi - Ld C Phi) [z]", z_obs);
  std::printf("section 6, p_f = %g rad/s, u = -K [x1 x4 x5]:\n", pf);
  print_poles("  eigenvalues", filter);
  std::printf("Kalman design: sigma = %g m, q = %g m, R = sigma^2 + q^2/12 = %.6g m^2, "
              "disturbance %g V/sqrt(Hz); %d doubling steps, residual %.2g\n",
              static_cast<double>(o.cfg.design_noise_std_m), static_cast<double>(o.cfg.design_resolution_m),
              kg.r_m2, static_cast<double>(o.cfg.disturbance_v_rt_hz), kg.iterations, kg.residual);
  print_matrix("  P (a-priori covariance)", kg.p);
  std::printf("  innovation variance S = %.6g m^2 (std %.4g m)\n", kg.s_m2, std::sqrt(kg.s_m2));
  print_figures("observer gain, poles (paper)", paper_obs);
  print_figures("observer gain, kalman", kalman_obs);
  return 0;
}

}  // namespace aquaservo::aquasim
