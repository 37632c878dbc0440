#include "aquaservo/plant_sim/loop_check.h"

#include <cmath>
#include <cstdio>

namespace aquaservo::plant_sim {

std::string format_numbers(const char* f, double a, double b, double c) {
  char buf[240];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

namespace {

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) { return format_numbers(f, a, b, c); }

}  // namespace

LoopPlant judged_plant(const params::ParamSet& p) {
  return {params::valve_of(p), kCheckDelayTicks};
}

LoopVerdict judge_loop(const params::ParamSet& p, const params::DesignCheck& d, double ts_s) {
  using C = params::DesignCode;
  LoopVerdict v;
  v.plant = judged_plant(p);
  v.code = d.code;
  v.reach_rad_s = d.resolved.reach_rad_s;
  const double wn = d.resolved.reach_rad_s;  // the design's reach (design_defaults.h)
  const double frac = p.check_min_dominant_per_wn;
  if (!d.ok()) {
    v.reason = params::describe(d.code);
    if (d.code == C::kDominantTooSlow)
      v.reason = fmt("the slowest closed-loop pole decays at %.4g rad/s, below "
                     "check.min_dominant_per_wn x reach = %.3g x %.4g rad/s",
                     -std::log(d.slowest_z_norm2) / (2.0 * ts_s), frac, wn) +
                 " (ideal valve): a design for another plant";
    return v;
  }
  for (const auto& z : closed_loop_poles(d, ts_s, v.plant))
    if (std::abs(z) > 1e-6) v.poles_z.push_back(z);
  v.slowest_decay_rad_s = 1e300;
  for (const auto& z : v.poles_z) {
    v.largest_z = std::max(v.largest_z, std::abs(z));
    v.slowest_decay_rad_s = std::min(v.slowest_decay_rad_s, -std::log(std::abs(z)) / ts_s);
  }
  const std::string with = v.plant.valve.dynamic()
                               ? fmt("with the %.4g Hz valve (damping %.2g) and a %.0f-tick delay",
                                     p.valve_bandwidth_hz, p.valve_damping, v.plant.delay_ticks)
                               : fmt("with the ideal valve and a %.0f-tick delay", v.plant.delay_ticks);
  if (!(v.largest_z < 1.0 - 1e-9)) {
    v.code = C::kValveLoopUnstable;
    v.reason = "the closed loop " + with + " is not stable: largest |z| = " + fmt("%.6f", v.largest_z);
    return v;
  }
  v.margins = loop_margins(d, ts_s, v.plant);
  v.noise = noise_gain(d, ts_s, v.plant);
  v.valve_noise_v_rms = v.noise.valve_v_per_m * p.sensor_noise_std_m;
  if (v.margins.has_gain_margin && 20.0 * std::log10(v.margins.gain_margin) < p.check_min_gain_margin_db) {
    v.code = C::kGainMargin;
    v.reason = fmt("the gain margin %.2f dB at %.4g rad/s is below check.min_gain_margin_db = %.3g dB",
                   20.0 * std::log10(v.margins.gain_margin), v.margins.phase_crossover_rad_s,
                   p.check_min_gain_margin_db) + " (" + with + ")";
    return v;
  }
  if (v.margins.has_phase_margin && v.margins.phase_margin_deg < p.check_min_phase_margin_deg) {
    v.code = C::kPhaseMargin;
    v.reason = fmt("the phase margin %.1f deg at %.4g rad/s is below check.min_phase_margin_deg = %.3g deg",
                   v.margins.phase_margin_deg, v.margins.gain_crossover_rad_s,
                   p.check_min_phase_margin_deg) + " (" + with + ")";
    return v;
  }
  const double noise_limit_v = p.check_max_valve_noise_fraction * p.valve_supply_limit_v;
  if (v.valve_noise_v_rms > noise_limit_v) {
    v.code = C::kValveNoise;
    v.reason = fmt("the valve noise %.3g V rms at sensor.noise_std_m = %.3g m exceeds "
                   "check.max_valve_noise_fraction x valve range = %.3g V",
                   v.valve_noise_v_rms, p.sensor_noise_std_m, noise_limit_v) +
               " (lower the observer poles or use design.observer_gain = kalman)";
    return v;
  }
  if (v.slowest_decay_rad_s < frac * wn) {
    v.code = C::kDominantTooSlow;
    v.reason = fmt("the slowest closed-loop pole decays at %.4g rad/s, below "
                   "check.min_dominant_per_wn x reach = %.3g x %.4g rad/s",
                   v.slowest_decay_rad_s, frac, wn) + " (" + with + ")";
    return v;
  }
  v.reason = params::describe(C::kOk);
  return v;
}

}  // namespace aquaservo::plant_sim
