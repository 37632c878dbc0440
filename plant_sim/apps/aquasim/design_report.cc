#include "design_report.h"

#include <cstdio>

namespace aquaservo::aquasim {

// Which of Kp and the poles are the set's own and which the plant-relative
// defaults (design_defaults.h).
void print_given(const params::ResolvedDesign& rd) {
  const auto tag = [](bool given) { return given ? "given" : "default"; };
  std::printf("  defaults: the paper's design scaled by lambda = %.6g (%s)\n", rd.scale,
              rd.scale_capped ? "capped: the observer's fastest pole at 0.8 x Nyquist" : "wn / 180 rad/s");
  std::printf("  Kp %g V/m (%s%s)\n", rd.kp_v_per_m, tag(rd.kp_given),
              rd.kp_given ? "" : ": 2500 x (0.01 / Kqa) x lambda^3 x (180 / wn)^2");
  std::printf("  feedback poles %g (%s), %g (%s), %g (%s) rad/s%s\n", rd.feedback_rad_s[0],
              tag(rd.feedback_given[0]), rd.feedback_rad_s[1], tag(rd.feedback_given[1]),
              rd.feedback_rad_s[2], tag(rd.feedback_given[2]), "; defaults -100, -300, 0 x lambda");
  std::printf("  observer poles %g (%s), %g (%s), %g (%s) rad/s%s\n", rd.observer_rad_s[0],
              tag(rd.observer_given[0]), rd.observer_rad_s[1], tag(rd.observer_given[1]),
              rd.observer_rad_s[2], tag(rd.observer_given[2]), "; defaults -600, -700, -800 x lambda");
  std::printf("  Kalman disturbance %g V/sqrt(Hz) (%s%s)\n", rd.disturbance_v_rt_hz,
              tag(rd.disturbance_given), rd.disturbance_given ? "" : ": 1e-3 x (0.01 / Kqa)");
  std::printf("  reach %g rad/s = min(wn, 565.5 rad/s, 2 pi valve.bandwidth_hz): the dominant-pole "
              "limit's unit\n", rd.reach_rad_s);
}

// The design check's own figures: the loop with the valve and the delay.
void print_check(const plant_sim::LoopVerdict& v, const params::ParamSet& set) {
  if (v.plant.valve.dynamic())
    std::printf("design check, loop with the %g Hz valve (damping %g, w_v = %.5g rad/s) and a "
                "%d-tick delay:\n", set.valve_bandwidth_hz, set.valve_damping, v.plant.valve.w_rad_s,
                v.plant.delay_ticks);
  else
    std::printf("design check, loop with the ideal valve and a %d-tick delay:\n", v.plant.delay_ticks);
  if (v.poles_z.empty()) {
    std::printf("  not judged (the firmware check refused first)\n");
    return;
  }
  std::printf("  closed loop: largest |z| %.6f; slowest pole decays at %.4g rad/s = %.3g x the "
              "reach %.4g rad/s = min(wn, 565.5 rad/s, valve) (limit %.3g)\n", v.largest_z,
              v.slowest_decay_rad_s, v.slowest_decay_rad_s / v.reach_rad_s, v.reach_rad_s,
              set.check_min_dominant_per_wn);
  if (v.largest_z >= 1.0) return;
  if (v.margins.has_gain_margin)
    std::printf("  gain margin %.2f dB at %.5g rad/s (limit %g dB)\n",
                20.0 * std::log10(v.margins.gain_margin), v.margins.phase_crossover_rad_s,
                set.check_min_gain_margin_db);
  else
    std::printf("  gain margin: none below Nyquist (limit %g dB)\n", set.check_min_gain_margin_db);
  if (v.margins.has_phase_margin)
    std::printf("  phase margin %.2f deg at %.5g rad/s (limit %g deg)\n", v.margins.phase_margin_deg,
                v.margins.gain_crossover_rad_s, set.check_min_phase_margin_deg);
  else
    std::printf("  phase margin: no gain crossover below Nyquist (limit %g deg)\n",
                set.check_min_phase_margin_deg);
  std::printf("  valve noise %.4g V rms per m rms; at sensor.noise_std_m = %g m: %.3g V rms "
              "(limit %g x %g V = %.3g V)\n", v.noise.valve_v_per_m, set.sensor_noise_std_m,
              v.valve_noise_v_rms, set.check_max_valve_noise_fraction, set.valve_supply_limit_v,
              set.check_max_valve_noise_fraction * set.valve_supply_limit_v);
}

}  // namespace aquaservo::aquasim
