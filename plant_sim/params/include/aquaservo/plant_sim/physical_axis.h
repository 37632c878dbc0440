// The axis as its data sheets describe it: cylinder bore, rod and dead
// volumes, the moving mass, the supply, the valve's rated flow, the fluid.
// Host-side keys of the parameter file (cylinder.*, load.*, supply.*,
// valve.rated_*, fluid.*): the firmware needs only the model derived from
// them (plant.*), so they are never stored on a board. derive_plant()
// turns them into Kqa, wn, delta and the nonlinear cylinder; the formulas
// are in docs/nonlinear_model.md ("From data sheets to the model").
#pragma once

#include <cstddef>
#include <string>

#include "aquaservo/core/model.h"
#include "aquaservo/plant_sim/cylinder.h"

namespace aquaservo::plant_sim {

/// The physical description, in the data sheets' units (as the keys name
/// them). A value of a key not given is its default (the table's).
struct PhysicalAxis {
  double bore_mm = 0.0;                  ///< piston diameter D (required)
  double rod_mm = 0.0;                   ///< rod diameter d (required)
  bool double_rod = false;               ///< the same rod on both sides (equal areas)
  double dead_volume_a_cm3 = 0.0;        ///< cap side: ports, manifold, hose to the valve
  double dead_volume_b_cm3 = 0.0;        ///< rod side, the same
  double leakage_l_per_min_per_bar = 0.0;  ///< cross-piston leakage per bar of p1 - p2
  double mass_kg = 0.0;                  ///< moving mass: load, piston, rod (required)
  double viscous_n_s_per_m = 0.0;        ///< viscous friction of seals and guides
  double coulomb_n = 0.0;                ///< Coulomb friction (the nonlinear plant only)
  double supply_bar = 0.0;               ///< supply pressure p_s (required)
  double tank_bar = 0.0;                 ///< return-line pressure p_t
  double rated_flow_l_per_min = 0.0;     ///< valve rated flow Q_N at full command (required)
  double rated_drop_bar = 70.0;          ///< total drop at Q_N (two edges in series)
  double bulk_modulus_bar = 22000.0;     ///< effective bulk modulus; water at 20 C
};

/// Number of physical keys.
inline constexpr std::size_t kPhysicalKeyCount = 14;

/// One physical key: its name, unit, accepted range and meaning.
struct PhysicalKey {
  const char* key;
  const char* unit;
  double min;
  double max;
  const char* help;
  bool required;  ///< must be given once any physical key is
};

/// The key table, in file order.
extern const PhysicalKey kPhysicalKeys[kPhysicalKeyCount];

/// Index of key in kPhysicalKeys, or kPhysicalKeyCount.
std::size_t find_physical_key(const std::string& key);

/// Sets key i from its text value; false with the reason in why (not a
/// number, outside the range, not true/false).
bool set_physical(PhysicalAxis& a, std::size_t i, const std::string& text, std::string& why);

/// Key i's value in a, as the file writes it.
std::string physical_value(const PhysicalAxis& a, std::size_t i);

/// The model the description gives, and the numbers it came from (SI).
struct DerivedPlant {
  double cap_area_m2 = 0.0;       ///< A1 = pi D^2 / 4 (double rod: as A2)
  double rod_area_m2 = 0.0;       ///< A2 = pi (D^2 - d^2) / 4
  double kv_m3_per_s_sqrt_pa = 0.0;  ///< per-edge coefficient K_v = Q_N / sqrt(dp_N / 2)
  double rest_p1_pa = 0.0;        ///< cap-side pressure at rest, balanced piston
  double rest_p2_pa = 0.0;        ///< rod-side pressure at rest
  double kqa_extend = 0.0;        ///< m/(s V), extending, no external load
  double kqa_retract = 0.0;       ///< m/(s V), retracting
  core::PlantParams plant{};      ///< Kqa (mean of the two), wn (stroke minimum), delta there
  double wn_hydraulic_rad_s = 0.0;  ///< omega_h at wn_at_m, leak- and friction-free
  double wn_at_m = 0.0;           ///< position of the minimum (stroke.min_m + x)
  double wn_mid_rad_s = 0.0;      ///< omega_h at mid-stroke, for comparison
  double delta_friction = 0.0;    ///< b / (2 m wn)
  double delta_leakage = 0.0;     ///< the rest of delta: cross-piston leakage
  CylinderParams cylinder{};      ///< the nonlinear plant of this axis
  bool ok = false;
  std::string error;              ///< why not ok (one line)
};

/// Derives the model of axis a over the stroke [stroke_min_m,
/// stroke_max_m] with a valve card of input_limit_v at full opening.
DerivedPlant derive_plant(const PhysicalAxis& a, double stroke_min_m, double stroke_max_m,
                          double input_limit_v);

/// The derivation as text for `aquasim params`: each derived value with
/// its formula and the position it holds for, one per '#' comment line.
std::string describe_derivation(const PhysicalAxis& a, const DerivedPlant& d);

}  // namespace aquaservo::plant_sim
