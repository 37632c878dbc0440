// The physical keys of the parameter file: table, parsing, formatting.
#include <optional>

#include "aquaservo/cli/numbers.h"
#include "aquaservo/plant_sim/physical_axis.h"

namespace aquaservo::plant_sim {

// Ranges: what a hydraulic positioning axis can be, wide enough for a
// 10 mm laboratory cylinder and a 500 mm press; values outside are typing
// errors (a bore in metres, a pressure in Pa).
const PhysicalKey kPhysicalKeys[kPhysicalKeyCount] = {
    {"cylinder.bore_mm", "mm", 5.0, 1000.0, "piston diameter D (cylinder data sheet)", true},
    {"cylinder.rod_mm", "mm", 0.0, 1000.0, "rod diameter d, below the bore", true},
    {"cylinder.double_rod", "-", 0.0, 1.0,
     "true: the same rod on both sides (equal areas); false: single rod", false},
    {"cylinder.dead_volume_a_cm3", "cm3", 0.0, 1.0e6,
     "cap-side volume at the retracted end: ports, manifold, hose to the valve", false},
    {"cylinder.dead_volume_b_cm3", "cm3", 0.0, 1.0e6,
     "rod-side volume at the extended end: ports, manifold, hose to the valve", false},
    {"cylinder.leakage_l_per_min_per_bar", "l/(min bar)", 0.0, 1.0,
     "cross-piston leakage per bar of chamber pressure difference", false},
    {"load.mass_kg", "kg", 0.1, 1.0e6, "moving mass: load, piston and rod", true},
    {"load.viscous_friction_n_s_per_m", "N s/m", 0.0, 1.0e8, "viscous friction of seals and guides",
     false},
    {"load.coulomb_friction_n", "N", 0.0, 1.0e6, "Coulomb (sliding) friction; nonlinear plant only",
     false},
    {"supply.pressure_bar", "bar", 1.0, 700.0, "supply pressure p_s at the valve (gauge)", true},
    {"supply.tank_pressure_bar", "bar", 0.0, 100.0, "return-line pressure p_t at the valve (gauge)",
     false},
    {"valve.rated_flow_l_per_min", "l/min", 0.05, 10000.0,
     "valve rated flow Q_N at full command (valve data sheet)", true},
    {"valve.rated_pressure_drop_bar", "bar", 1.0, 700.0,
     "total pressure drop at the rated flow, both edges (70 bar is the common rating)", false},
    {"fluid.bulk_modulus_bar", "bar", 1000.0, 30000.0,
     "effective bulk modulus (water 22000, mineral oil 14000-17000; lower with air and hoses)", false},
};

namespace {

// Member for each key, in table order (the bool is read as 0/1).
double* field(PhysicalAxis& a, std::size_t i) {
  double* const f[kPhysicalKeyCount] = {&a.bore_mm,
                                        &a.rod_mm,
                                        nullptr,
                                        &a.dead_volume_a_cm3,
                                        &a.dead_volume_b_cm3,
                                        &a.leakage_l_per_min_per_bar,
                                        &a.mass_kg,
                                        &a.viscous_n_s_per_m,
                                        &a.coulomb_n,
                                        &a.supply_bar,
                                        &a.tank_bar,
                                        &a.rated_flow_l_per_min,
                                        &a.rated_drop_bar,
                                        &a.bulk_modulus_bar};
  return f[i];
}

constexpr std::size_t kDoubleRod = 2;

}  // namespace

std::size_t find_physical_key(const std::string& key) {
  for (std::size_t i = 0; i < kPhysicalKeyCount; ++i)
    if (key == kPhysicalKeys[i].key) return i;
  return kPhysicalKeyCount;
}

bool set_physical(PhysicalAxis& a, std::size_t i, const std::string& text, std::string& why) {
  const PhysicalKey& k = kPhysicalKeys[i];
  if (i == kDoubleRod) {
    if (text != "true" && text != "false") {
      why = "not a value of this key; accepted: true|false";
      return false;
    }
    a.double_rod = text == "true";
    return true;
  }
  const std::optional<double> v = cli::decimal(text);
  if (!v || !(*v >= k.min && *v <= k.max)) {
    why = std::string(v ? "out of range" : "not a number") + "; accepted: " + cli::shortest(k.min) +
          " to " + cli::shortest(k.max) + " " + k.unit;
    return false;
  }
  *field(a, i) = *v;
  return true;
}

std::string physical_value(const PhysicalAxis& a, std::size_t i) {
  if (i == kDoubleRod) return a.double_rod ? "true" : "false";
  PhysicalAxis copy = a;
  return cli::shortest(*field(copy, i));
}

}  // namespace aquaservo::plant_sim
