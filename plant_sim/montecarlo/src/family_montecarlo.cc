#include "aquaservo/plant_sim/family_montecarlo.h"

#include <cmath>
#include <cstdio>

#include "aquaservo/plant_sim/montecarlo.h"
#include "aquaservo/plant_sim/noise.h"

namespace aquaservo::plant_sim {
namespace {

// splitmix64 of (seed, draw): each draw's stream stands alone.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double scaled(double v, GaussianNoise& rng) {
  return v * (1.0 - kFamilyMcSpread + 2.0 * kFamilyMcSpread * rng.uniform());
}

// The reason's class: its text up to the first number (the same check
// refusing with other numbers counts once).
std::string reason_class(const std::string& r) {
  const std::size_t i = r.find_first_of("0123456789");
  return i == std::string::npos ? r : r.substr(0, i);
}

}  // namespace

FamilyMcDraw run_family_draw(const ParamFileResult& f, std::uint64_t seed, std::uint64_t draw) {
  FamilyMcDraw d;
  GaussianNoise rng(mix(seed ^ mix(draw)));
  PhysicalAxis a = f.physical->axis;
  a.bore_mm = scaled(a.bore_mm, rng);
  a.rod_mm = scaled(a.rod_mm, rng);
  if (a.rod_mm > 0.9 * a.bore_mm) a.rod_mm = 0.9 * a.bore_mm;  // a rod inside its bore
  a.mass_kg = scaled(a.mass_kg, rng);
  a.viscous_n_s_per_m = scaled(a.viscous_n_s_per_m, rng);
  a.coulomb_n = scaled(a.coulomb_n, rng);
  a.leakage_l_per_min_per_bar = scaled(a.leakage_l_per_min_per_bar, rng);
  a.dead_volume_a_cm3 = scaled(a.dead_volume_a_cm3, rng);
  a.dead_volume_b_cm3 = scaled(a.dead_volume_b_cm3, rng);
  a.supply_bar = scaled(a.supply_bar, rng);
  a.rated_flow_l_per_min = scaled(a.rated_flow_l_per_min, rng);
  a.bulk_modulus_bar = scaled(a.bulk_modulus_bar, rng);
  params::ParamSet p = f.params;
  p.valve_bandwidth_hz = scaled(p.valve_bandwidth_hz, rng);
  const DerivedPlant dp = derive_plant(a, p.stroke_min_m, p.stroke_max_m, core::kSupplyLimitV);
  if (!dp.ok) {
    d.reason = "derivation: " + dp.error;
    return d;
  }
  // The commissioning engineer's file for the drawn rig: the derived
  // model and direction ratio, everything else as the file says.
  p.plant_kqa_m_per_s_per_v = dp.plant.kqa_mps_per_v;
  p.plant_wn_rad_s = dp.plant.wn_rad_s;
  p.plant_damping = dp.plant.delta;
  if (f.params.valve_extend_retract_ratio != 1.0) p.valve_extend_retract_ratio = dp.kqa_extend / dp.kqa_retract;
  d.wn_rad_s = p.plant_wn_rad_s;
  d.kqa = p.plant_kqa_m_per_s_per_v;
  const params::DesignCheck c = params::check_design(p);
  const LoopVerdict v = judge_loop(p, c, core::kControlPeriodS);
  d.reason = v.reason;
  d.accepted = c.ok() && v.ok();
  if (!d.accepted) return d;
  d.gain_margin_db = v.margins.has_gain_margin ? 20.0 * std::log10(v.margins.gain_margin) : INFINITY;
  d.phase_margin_deg = v.margins.phase_margin_deg;
  d.run = run_family(family_spec(p, dp.cylinder, kFamilyRuns[0], kFamilySeed + draw));
  d.stable = std::isfinite(d.run.settle_s) && d.run.tail_pp_m <= 20e-6 && d.run.tail_max_u_v < p.valve_supply_limit_v;
  return d;
}

FamilyMcSummary run_family_mc(const FamilyMember& m, int n, std::uint64_t seed) {
  FamilyMcSummary s;
  s.name = m.name;
  std::vector<double> settle, gm, pm;
  for (int i = 0; i < n; ++i) {
    const FamilyMcDraw d = run_family_draw(m.file, seed, static_cast<std::uint64_t>(i));
    ++s.draws;
    if (!d.accepted) {
      const std::string r = reason_class(d.reason);
      std::size_t k = 0;
      while (k < s.refusals.size() && s.refusals[k] != r) ++k;
      if (k == s.refusals.size()) {
        s.refusals.push_back(r);
        s.refusal_counts.push_back(0);
      }
      ++s.refusal_counts[k];
      continue;
    }
    ++s.accepted;
    s.stable += d.stable;
    settle.push_back(d.run.settle_s);
    gm.push_back(d.gain_margin_db);
    pm.push_back(d.phase_margin_deg);
  }
  if (!settle.empty()) {
    s.settle_median_s = percentile(settle, 50);
    s.settle_p5_s = percentile(settle, 5);
    s.settle_p95_s = percentile(settle, 95);
    s.gm_min_db = percentile(gm, 0);
    s.gm_median_db = percentile(gm, 50);
    s.pm_min_deg = percentile(pm, 0);
    s.pm_median_deg = percentile(pm, 50);
  }
  return s;
}

std::string family_mc_markdown(const std::vector<FamilyMcSummary>& all, std::uint64_t seed) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "seed %llu, +-%.0f %% uniform draws; 5 %% move settle time over accepted draws\n\n",
                static_cast<unsigned long long>(seed), 100.0 * kFamilyMcSpread);
  std::string s = buf;
  s += "| cylinder | draws | accepted | stable | settle median (p5-p95) s | GM min / median dB | "
       "PM min / median ° | refusals |\n|---|---|---|---|---|---|---|---|\n";
  for (const FamilyMcSummary& m : all) {
    std::string ref;
    for (std::size_t k = 0; k < m.refusals.size(); ++k)
      ref += (k ? "; " : "") + std::to_string(m.refusal_counts[k]) + "x " + m.refusals[k];
    std::snprintf(buf, sizeof buf, "| %s | %d | %d | %d | %.3f (%.3f-%.3f) | %.2f / %.2f | %.1f / %.1f | %s |\n",
                  m.name.c_str(), m.draws, m.accepted, m.stable, m.settle_median_s, m.settle_p5_s,
                  m.settle_p95_s, m.gm_min_db, m.gm_median_db, m.pm_min_deg, m.pm_median_deg,
                  ref.empty() ? "none" : ref.c_str());
    s += buf;
  }
  return s;
}

}  // namespace aquaservo::plant_sim
