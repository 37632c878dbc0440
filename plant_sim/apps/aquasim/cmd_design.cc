// `aquasim design`: prints every matrix of the design, computed by the same
// constexpr routines that build the firmware's tables.
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "aquaservo/core/config.h"
#include "aquaservo/core/gains.h"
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

}  // namespace

Command design_command(DesignOptions& o) {
  using L = core::ConfigLimits;
  return {"aquasim design", "prints every matrix and pole set of the design (sections 3-6), as the firmware's tables compute them", {
      option("--json", o.json, "print JSON instead of text"),
      number("--pf", "RAD_S", "rad/s", o.pf_rad_s, L::kMinPfRadS, L::kMaxPfRadS,
             "differentiator filter pole for the section-6 eigenvalues"),
  }, ""};
}

int cmd_design(int argc, char** argv) {
  DesignOptions o;
  if (!parse(design_command(o), argc, argv)) return 0;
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
    std::printf("  \"pf\": %.17g,\n  \"filter_loop_eigenvalues\": %s\n}\n", pf,
                json_poles(filter).c_str());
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
  return 0;
}

}  // namespace aquaservo::aquasim
