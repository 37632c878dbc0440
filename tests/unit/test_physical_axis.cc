// From data sheets to the model (plant_sim/params physical_axis.h):
// the derivation against values computed by hand from the closed forms
// (Merritt), the paper's actuator described physically against the
// paper's Kqa, wn, delta and against the nonlinear plant's own
// linearisation, and the parameter file's rules for the physical keys.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "aquaservo/plant_sim/linearise.h"
#include "aquaservo/plant_sim/param_file.h"
#include "aquaservo/plant_sim/physical_axis.h"
#include "check.h"

using namespace aquaservo;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Double rod 40/20 mm, no dead volume, no leakage, 200 kg, 100 bar,
// 20 l/min at 70 bar, 0.4 m stroke. By hand: A = pi/4 (0.04^2 - 0.02^2)
// = 9.42478e-4 m^2; Kqa = Q_N / (10 V A) sqrt(ps / dp_N) = 0.0422726
// m/(s V); omega_h = sqrt(4 beta A / (L m)) = 321.98 rad/s at mid-stroke;
// delta = b / (2 m omega_h) = 0.038822 with b = 5000 N s/m.
void test_double_rod_by_hand() {
  plant_sim::PhysicalAxis a;
  a.bore_mm = 40;
  a.rod_mm = 20;
  a.double_rod = true;
  a.mass_kg = 200;
  a.viscous_n_s_per_m = 5000;
  a.supply_bar = 100;
  a.rated_flow_l_per_min = 20;
  const plant_sim::DerivedPlant d = plant_sim::derive_plant(a, 0.0, 0.4, 10.0);
  CHECK(d.ok);
  const double area = 0.25 * kPi * (0.04 * 0.04 - 0.02 * 0.02);
  CHECK_REL(d.cap_area_m2, 9.42478e-4, 1e-6);
  CHECK_REL(d.rod_area_m2, area, 1e-15);
  CHECK_REL(d.plant.kqa_mps_per_v, 0.0422726, 1e-5);
  CHECK_REL(d.plant.kqa_mps_per_v, 20.0 / 60000.0 / (10.0 * area) * std::sqrt(100.0 / 70.0), 1e-12);
  CHECK_REL(d.kqa_extend, d.kqa_retract, 1e-12);  // equal areas: no direction asymmetry
  CHECK_NEAR(d.wn_at_m, 0.2, 1e-12);              // the minimum at mid-stroke
  CHECK_REL(d.wn_hydraulic_rad_s, 321.98, 1e-4);
  CHECK_REL(d.wn_hydraulic_rad_s, std::sqrt(4.0 * 2.2e9 * area / (0.4 * 200.0)), 1e-12);
  CHECK_REL(d.plant.wn_rad_s, d.wn_hydraulic_rad_s, 1e-12);  // no leakage: no coupling term
  CHECK_REL(d.plant.delta, 5000.0 / (2.0 * 200.0 * d.wn_hydraulic_rad_s), 1e-9);
  CHECK_REL(d.plant.delta, 0.038822, 1e-4);
  // Cross-piston leakage adds Merritt's (c_L / A) sqrt(beta m / V_t) for
  // equal areas (with c_L per unit of p1 - p2): 1e-3 l/(min bar).
  a.leakage_l_per_min_per_bar = 1e-3;
  const plant_sim::DerivedPlant l = plant_sim::derive_plant(a, 0.0, 0.4, 10.0);
  const double cl = 1e-3 * 1e-3 / 60.0 / 1e5;
  const double vt = area * 0.4;
  // Merritt's form uses omega_h; the exact quadratic's wn is higher by
  // sqrt(1 + b c_L / A^2) = 1.00047 here, so the two agree to 0.1 %.
  CHECK_REL(l.delta_leakage, cl / area * std::sqrt(2.2e9 * 200.0 / vt), 1e-3);
}

// Single rod without dead volumes: the minimum of omega_h lies at
// x = L / (1 + sqrt(A2/A1)) from the retracted end (reference notes),
// past mid-stroke; extend/retract gains differ by sqrt(A1/A2).
void test_single_rod_minimum() {
  plant_sim::PhysicalAxis a;
  a.bore_mm = 63;
  a.rod_mm = 36;
  a.mass_kg = 500;
  a.supply_bar = 160;
  a.rated_flow_l_per_min = 40;
  a.dead_volume_a_cm3 = 0;
  a.dead_volume_b_cm3 = 0;
  const plant_sim::DerivedPlant d = plant_sim::derive_plant(a, 0.0, 0.6, 10.0);
  CHECK(d.ok);
  const double alpha = (63.0 * 63.0 - 36.0 * 36.0) / (63.0 * 63.0);
  CHECK_REL(d.wn_at_m, 0.6 / (1.0 + std::sqrt(alpha)), 1e-12);
  CHECK(d.wn_at_m > 0.3);
  CHECK_REL(d.kqa_extend / d.kqa_retract, std::sqrt(1.0 / alpha), 1e-12);
  CHECK(d.wn_mid_rad_s > d.wn_hydraulic_rad_s);
  // The offset in the position: a stroke from 0.1 m moves the minimum with it.
  const plant_sim::DerivedPlant s = plant_sim::derive_plant(a, 0.1, 0.7, 10.0);
  CHECK_NEAR(s.wn_at_m - d.wn_at_m, 0.1, 1e-12);
}

std::string file_text(const char* path) {
  std::string text;
  if (FILE* f = std::fopen(path, "rb")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
    std::fclose(f);
  }
  return text;
}

// The shipped file of the paper's actuator: derived Kqa and wn within 2 %
// of the paper's 0.01 m/(s V) and 180 rad/s (the bound), and the
// nonlinear plant built from it, linearised where wn is lowest, agrees
// with the derivation within 2 %.
void test_paper_actuator(const char* path) {
  const plant_sim::ParamFileResult r = plant_sim::parse_param_text(file_text(path), path);
  CHECK(r.ok);
  if (!r.ok) {
    std::printf("%s\n", r.error.c_str());
    return;
  }
  CHECK(r.physical.has_value() && r.warnings.empty());
  const plant_sim::DerivedPlant& d = r.physical->derived;
  CHECK_REL(d.plant.kqa_mps_per_v, 0.01, 0.02);
  CHECK_REL(d.plant.wn_rad_s, 180.0, 0.02);
  CHECK_REL(d.plant.delta, 0.1, 0.05);
  CHECK(r.params.plant_kqa_m_per_s_per_v == d.plant.kqa_mps_per_v);
  CHECK(r.params.plant_wn_rad_s == d.plant.wn_rad_s);
  const plant_sim::LinearFit f = plant_sim::linearise_at(d.cylinder, d.wn_at_m);
  CHECK(f.ok);
  CHECK_REL(f.plant.kqa_mps_per_v, d.plant.kqa_mps_per_v, 0.02);
  CHECK_REL(f.plant.wn_rad_s, d.plant.wn_rad_s, 0.02);
  std::printf("paper actuator: derived Kqa %.6g wn %.6g delta %.4g at %.4g m; "
              "nonlinear linearisation Kqa %.6g wn %.6g delta %.4g\n",
              d.plant.kqa_mps_per_v, d.plant.wn_rad_s, d.plant.delta, d.wn_at_m,
              f.plant.kqa_mps_per_v, f.plant.wn_rad_s, f.plant.delta);
  // Written back (aquasim params --params FILE) it reads to the same set,
  // without an override warning.
  const std::string out = plant_sim::format_param_file(r.params, &*r.physical);
  const plant_sim::ParamFileResult back = plant_sim::parse_param_text(out, "back");
  CHECK(back.ok && back.warnings.empty() && back.physical.has_value());
  CHECK(plant_sim::format_param_file(back.params, &*back.physical) == out);
}

// Every file of the family (docs/cylinders): it reads, derives a model
// inside the parameter set's ranges, and the nonlinear plant it builds,
// linearised where wn is lowest, agrees with the derivation: Kqa within
// 2 %, wn within 2 % (measured: worst below 1 %). The family spans the
// issue's ranges: bore 25..125 mm, stroke 0.1..1 m, mass 5..5000 kg,
// supply 50..210 bar, rated flow 4..100 l/min, water and oil.
void test_family(const char* dir) {
  int files = 0;
  double bore_lo = 1e9, bore_hi = 0, mass_lo = 1e9, mass_hi = 0, flow_lo = 1e9, flow_hi = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".params") continue;
    ++files;
    const std::string path = e.path().string();
    const plant_sim::ParamFileResult r = plant_sim::parse_param_text(file_text(path.c_str()), path);
    CHECK(r.ok && r.physical.has_value());
    if (!r.ok || !r.physical) {
      std::printf("%s\n", r.error.c_str());
      continue;
    }
    const plant_sim::PhysicalAxis& a = r.physical->axis;
    const plant_sim::DerivedPlant& d = r.physical->derived;
    bore_lo = std::fmin(bore_lo, a.bore_mm), bore_hi = std::fmax(bore_hi, a.bore_mm);
    mass_lo = std::fmin(mass_lo, a.mass_kg), mass_hi = std::fmax(mass_hi, a.mass_kg);
    flow_lo = std::fmin(flow_lo, a.rated_flow_l_per_min);
    flow_hi = std::fmax(flow_hi, a.rated_flow_l_per_min);
    const plant_sim::LinearFit f = plant_sim::linearise_at(d.cylinder, d.wn_at_m);
    CHECK(f.ok);
    CHECK_REL(f.plant.kqa_mps_per_v, d.plant.kqa_mps_per_v, 0.02);
    CHECK_REL(f.plant.wn_rad_s, d.plant.wn_rad_s, 0.02);
    std::printf("%-22s Kqa %.4g (lin %+.2f %%) wn %.4g (lin %+.2f %%) at %.3g m, delta %.3g (lin %.3g)\n",
                e.path().filename().c_str(), d.plant.kqa_mps_per_v,
                100.0 * (f.plant.kqa_mps_per_v / d.plant.kqa_mps_per_v - 1.0), d.plant.wn_rad_s,
                100.0 * (f.plant.wn_rad_s / d.plant.wn_rad_s - 1.0), d.wn_at_m, d.plant.delta,
                f.plant.delta);
  }
  CHECK(files >= 10);
  CHECK(bore_lo <= 25 && bore_hi >= 125 && mass_lo <= 5 && mass_hi >= 5000);
  CHECK(flow_lo <= 4 && flow_hi >= 100);
}

void test_file_rules() {
  const std::string base =
      "cylinder.bore_mm = 50\ncylinder.rod_mm = 28\nload.mass_kg = 850\n"
      "supply.pressure_bar = 140\nvalve.rated_flow_l_per_min = 8.4\n"
      "cylinder.dead_volume_a_cm3 = 20\ncylinder.dead_volume_b_cm3 = 20\n"
      "load.viscous_friction_n_s_per_m = 30000\n";
  // plant.* beside the physical keys overrides, with a warning naming both values.
  auto r = plant_sim::parse_param_text(base + "plant.wn_rad_s = 150\n", "o.txt");
  CHECK(r.ok && r.params.plant_wn_rad_s == 150.0 && r.warnings.size() == 1);
  CHECK(r.ok && r.warnings[0].find("o.txt:9: plant.wn_rad_s = 150 overrides") == 0);
  // A missing required key is named.
  r = plant_sim::parse_param_text("cylinder.bore_mm = 50\nload.mass_kg = 850\n", "m.txt");
  CHECK(!r.ok && r.error.find("cylinder.rod_mm is missing") != std::string::npos);
  // Bad values, duplicates and impossible geometry name the line or the reason.
  r = plant_sim::parse_param_text(base + "cylinder.bore_mm = 60\n", "d.txt");
  CHECK(!r.ok && r.error.find("d.txt:9: duplicate key 'cylinder.bore_mm'") == 0);
  r = plant_sim::parse_param_text(base + "cylinder.double_rod = yes\n", "b.txt");
  CHECK(!r.ok && r.error.find("b.txt:9: cylinder.double_rod = 'yes'") == 0);
  r = plant_sim::parse_param_text(base + "supply.tank_pressure_bar = 1e9\n", "t.txt");
  CHECK(!r.ok && r.error.find("t.txt:9:") == 0 && r.error.find("accepted: 0 to 100 bar") != std::string::npos);
  r = plant_sim::parse_param_text("cylinder.bore_mm = 50\ncylinder.rod_mm = 60\nload.mass_kg = 850\n"
                                  "supply.pressure_bar = 140\nvalve.rated_flow_l_per_min = 8.4\n", "g.txt");
  CHECK(!r.ok && r.error.find("rod_mm must be below") != std::string::npos);
  // A derived value outside the field's range is refused, not clipped:
  // 5000 l/min on a 50 mm bore is a speed per volt above 1 m/(s V).
  r = plant_sim::parse_param_text(base + "valve.rated_flow_l_per_min = 5000\n", "k.txt");
  CHECK(!r.ok);
  // The nonlinear plant of the file: the physical cylinder, or the
  // default one exactly for the default plant; stroke.min_m must be 0.
  r = plant_sim::parse_param_text(base, "n.txt");
  plant_sim::CylinderParams c{};
  std::string note, why;
  CHECK(r.ok && plant_sim::nonlinear_cylinder_of(r.params, &*r.physical, c, note, why));
  CHECK(c.mass_kg == 850.0);
  CHECK_REL(c.dead_volume_b_m3, 20e-6, 1e-15);
  const plant_sim::ParamFileResult def = plant_sim::parse_param_text("", "empty");
  CHECK(plant_sim::nonlinear_cylinder_of(def.params, nullptr, c, note, why));
  CHECK(c.kv_m3_per_s_sqrt_pa == plant_sim::nonlinear_defaults().kv_m3_per_s_sqrt_pa);
  const plant_sim::ParamFileResult off = plant_sim::parse_param_text("stroke.min_m = 0.1\n", "s");
  CHECK(!plant_sim::nonlinear_cylinder_of(off.params, nullptr, c, note, why));
  CHECK(why.find("stroke.min_m must be 0") != std::string::npos);
}

}  // namespace

int main() {
  test_double_rod_by_hand();
  test_single_rod_minimum();
  test_paper_actuator(AQUASERVO_CYLINDERS_DIR "/paper_actuator.params");
  test_family(AQUASERVO_CYLINDERS_DIR);
  test_file_rules();
  return aquaservo::test::finish("test_physical_axis");
}
