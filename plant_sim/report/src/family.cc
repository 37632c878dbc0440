#include "aquaservo/plant_sim/family.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "aquaservo/motion/limits.h"
#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/move_metrics.h"
#include "aquaservo/plant_sim/sil_run.h"

namespace aquaservo::plant_sim {
namespace {

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) { return format_numbers(f, a, b, c); }

double noise_of(const params::ParamSet& p) {
  return p.sensor_noise_std_m > 0.0 ? p.sensor_noise_std_m : kFamilyNoiseM;
}

}  // namespace

bool read_family(const std::string& dir, std::vector<FamilyMember>& out, std::string& why) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<std::string> paths;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".params") paths.push_back(it->path().string());
  if (ec) {
    why = dir + ": " + ec.message();
    return false;
  }
  if (paths.empty()) {
    why = dir + ": no .params files";
    return false;
  }
  std::sort(paths.begin(), paths.end());
  out.clear();
  for (const std::string& path : paths) {
    FamilyMember m{fs::path(path).stem().string(), read_param_file(path)};
    if (!m.file.ok) {
      why = m.file.error;
      return false;
    }
    out.push_back(std::move(m));
  }
  return true;
}

RunSpec family_spec(const ParamFileResult& f, const FamilyRunKind& k, std::uint64_t seed) {
  CylinderParams cyl{};
  std::string note, why;
  const bool ok = nonlinear_cylinder_of(f.params, f.physical ? &*f.physical : nullptr, cyl, note, why);
  RunSpec spec = family_spec(f.params, cyl, k, seed);
  spec.cylinder_given = ok;
  return spec;
}

RunSpec family_spec(const params::ParamSet& p, const CylinderParams& cyl, const FamilyRunKind& k,
                    std::uint64_t seed) {
  RunSpec spec{};
  spec.axis = p;
  spec.converters.noise_std_m = noise_of(p);
  spec.converters.seed = seed;
  spec.plant = PlantKind::kNonlinear;
  spec.cylinder = cyl;
  spec.cylinder_given = true;
  const double stroke = p.stroke_max_m - p.stroke_min_m;
  spec.setpoint.kind = k.step ? SetpointKind::kStep : SetpointKind::kMove;
  spec.setpoint.start_m = p.stroke_min_m + 0.25 * stroke;
  spec.setpoint.target_m = spec.setpoint.start_m + k.fraction * stroke;
  spec.setpoint.limits = motion::default_limits(params::plant_of(p), p.valve_supply_limit_v, params::valve_of(p));
  // Inside the generator's accepted ranges (a fast drawn rig's default
  // velocity can pass 0.5 m/s, its jerk 1e6 m/s^3).
  using R = motion::LimitRanges;
  motion::Limits& lim = spec.setpoint.limits;
  lim.velocity_mps = std::min(lim.velocity_mps, R::kMaxVelocityMps);
  lim.accel_mps2 = std::min(lim.accel_mps2, R::kMaxAccelMps2);
  lim.jerk_mps3 = std::min(lim.jerk_mps3, R::kMaxJerkMps3);
  spec.supervised = k.step;  // run_sil supervises a step setpoint only
  // The innovation monitor normalised by the Kalman filter's own S, as
  // aquasim run configures it for a Kalman set (docs/supervisor.md).
  if (p.design_observer_gain == static_cast<std::uint8_t>(core::ObserverGain::kKalman))
    spec.supervisor = supervisor_config_for(params::check_design(p).config, noise_of(p));
  // Long enough to settle and leave a quiet fifth: twice the profile's
  // rough length (cruise plus two ramps), then 1 s (a P loop's last creep
  // into the target, 20-30 um on a heavy axis, is over by then).
  const motion::Limits& l = spec.setpoint.limits;
  const double rough_s = k.step ? 0.0
                                : k.fraction * stroke / static_cast<double>(l.velocity_mps) +
                                      2.0 * static_cast<double>(l.velocity_mps / l.accel_mps2);
  spec.ticks = static_cast<std::int64_t>(std::ceil((2.0 * rough_s + 1.0) * 1000.0));
  return spec;
}

FamilyRun run_family(const ParamFileResult& f, const FamilyRunKind& k, std::uint64_t seed) {
  return run_family(family_spec(f, k, seed));
}

FamilyRun run_family(const RunSpec& spec) {
  const Trace t = run_sil(spec);
  FamilyRun j;
  j.step = spec.setpoint.kind == SetpointKind::kStep;
  j.start_m = spec.setpoint.start_m;
  j.target_m = spec.setpoint.target_m;
  const MoveMetrics m = move_metrics(t, {0, t.rows.size()}, j.start_m, j.target_m);
  j.settle_s = m.settled ? m.move_time_s : NAN;
  j.overshoot_pct = m.overshoot_pct;
  // The profile's own duration: the row after the last one whose reference
  // differs from the target by more than a float step.
  for (std::size_t i = t.rows.size(); i-- > 0;)
    if (std::fabs(t.rows[i].r_m - j.target_m) > 1e-6) {
      j.profile_s = t.rows[std::min(i + 1, t.rows.size() - 1)].t_s;
      break;
    }
  const std::size_t tail = t.rows.size() - t.rows.size() / 5;
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = tail; i < t.rows.size(); ++i) {
    lo = std::min(lo, t.rows[i].x[0]);
    hi = std::max(hi, t.rows[i].x[0]);
    j.tail_max_u_v = std::max(j.tail_max_u_v, std::fabs(t.rows[i].u_v));
  }
  j.tail_pp_m = hi - lo;
  for (const TraceRow& r : t.rows)
    if (r.fault_taken != 0 && j.faults++ == 0) j.first_fault = r.fault_taken;
  return j;
}

std::string family_table_markdown(const std::vector<FamilyMember>& family) {
  std::string s =
      "| file | Kqa m/(s V) | ωn rad/s (at m) | δ | valve Hz (ζ) | feedback poles, Kp | observer | "
      "GM dB | PM ° | slowest pole rad/s (reach) | 5 % move: settle / profile s, overshoot | "
      "50 % move: settle / profile s, overshoot | 1 % step: settle s, overshoot |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const FamilyMember& m : family) {
    const params::ParamSet& p = m.file.params;
    const params::DesignCheck d = params::check_design(p);
    const LoopVerdict v = judge_loop(p, d, core::kControlPeriodS);
    const double wn_at = m.file.physical ? m.file.physical->derived.wn_at_m : NAN;
    s += "| `" + m.name + "` | " + fmt("%.4g", p.plant_kqa_m_per_s_per_v) + " | " +
         fmt("%.4g (%.3g)", p.plant_wn_rad_s, wn_at) + " | " + fmt("%.3g", p.plant_damping) + " | " +
         (p.valve_bandwidth_hz > 0.0 ? fmt("%g (%g)", p.valve_bandwidth_hz, p.valve_damping) : "ideal") +
         " | " +
         fmt("%.4g, %.4g, %g", d.resolved.feedback_rad_s[0], d.resolved.feedback_rad_s[1],
             d.resolved.feedback_rad_s[2]) +
         fmt("; %.4g V/m", d.resolved.kp_v_per_m) + " | " +
         (p.design_observer_gain == static_cast<std::uint8_t>(core::ObserverGain::kKalman)
              ? fmt("Kalman, %.3g m, %.3g V/√Hz", p.design_kalman_noise_std_m, d.resolved.disturbance_v_rt_hz)
              : fmt("poles %.4g, %.4g, %.4g", d.resolved.observer_rad_s[0], d.resolved.observer_rad_s[1],
                    d.resolved.observer_rad_s[2])) +
         " | ";
    if (!v.ok()) {
      s += "refused: " + v.reason + " | | | | | |\n";
      continue;
    }
    s += fmt("%.2f", 20.0 * std::log10(v.margins.gain_margin)) + " | " + fmt("%.1f", v.margins.phase_margin_deg) +
         " | " + fmt("%.3g (%.4g)", v.slowest_decay_rad_s, v.reach_rad_s) + " | ";
    for (const FamilyRunKind& k : kFamilyRuns) {
      const FamilyRun r = run_family(m.file, k);
      if (k.step)
        s += fmt("%.3f, %.2f %%", r.settle_s, r.overshoot_pct);
      else
        s += fmt("%.3f / %.3f, %.2f %%", r.settle_s, r.profile_s, r.overshoot_pct);
      s += " |";
      if (!k.step) s += " ";
    }
    s += "\n";
  }
  return s;
}

}  // namespace aquaservo::plant_sim
