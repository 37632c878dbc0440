#include "paper_motion.h"

#include <cmath>
#include <cstdio>

#include "aquaservo/motion/limits.h"
#include "aquaservo/plant_sim/sil_run.h"

namespace aquaservo::aquasim {
namespace {

using plant_sim::Panel;
using plant_sim::RunSpec;
using plant_sim::Series;
using plant_sim::Trace;

constexpr double kStarts[2] = {0.275, 0.250};
constexpr double kTarget = 0.280;

RunSpec move_spec(double start_m, double target_m, long ticks) {
  RunSpec s;
  s.setpoint.kind = plant_sim::SetpointKind::kMove;
  s.setpoint.start_m = start_m;
  s.setpoint.target_m = target_m;
  s.ticks = ticks;
  return s;
}

Series curve(std::string label, const Trace& t, double (*get)(const plant_sim::TraceRow&),
             const char* color, bool dashed = false) {
  Series s;
  s.label = std::move(label);
  for (const auto& r : t.rows) {
    s.x.push_back(r.t_s);
    s.y.push_back(get(r));
  }
  s.color = color;
  s.dashed = dashed;
  return s;
}

std::string f(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// Judged against the move's target, not the last row's reference: the
// same figures once the profile has arrived, the truthful ones if not.
plant_sim::Summary summary(const Trace& t, double start_m, double target_m) {
  return plant_sim::summarize(t, start_m, target_m);
}

}  // namespace

MotionRuns run_motion_cases() {
  MotionRuns m;
  for (int i = 0; i < 2; ++i) {
    RunSpec step;
    step.scenario = i == 0 ? plant_sim::Scenario::kShort : plant_sim::Scenario::kLong;
    m.step[i] = plant_sim::run_sil(step);
    m.profiled[i] = plant_sim::run_sil(move_spec(kStarts[i], kTarget, 600));
  }
  const double scales[3] = {1.0, 0.8, 1.2};
  for (int i = 0; i < 3; ++i) {
    RunSpec s = move_spec(0.25, 0.30, 1000);
    s.scales.kqa = scales[i];
    m.follow[i] = plant_sim::run_sil(s);
  }
  RunSpec slow = move_spec(0.25, 0.30, 1000);
  slow.scales.kqa = 0.8;
  slow.setpoint.limits = motion::default_limits(
      {0.8 * core::kNominalPlant.kqa_mps_per_v, core::kNominalPlant.wn_rad_s, core::kNominalPlant.delta});
  m.follow_slow = plant_sim::run_sil(slow);
  return m;
}

std::vector<Panel> motion_panels(const MotionRuns& m) {
  const char* names[2] = {"Short move 0.275 -> 0.28 m", "Long move 0.25 -> 0.28 m"};
  const char* kStep = "#d62728";
  const char* kProfile = "#1f77b4";
  std::vector<Panel> rows[4];
  for (int i = 0; i < 2; ++i) {
    const Trace& s = m.step[i];
    const Trace& p = m.profiled[i];
    Panel pos{std::string(names[i]) + ": position", "t [s]", "position [m]", {}};
    // The profile solid, the step law dashed over it: both visible where they
    // meet. The S-curve reference is not drawn: x1 lies on it within
    // microns (the following-error panel shows the difference).
    pos.series.push_back(curve("x1, profile + feedforward (on its reference)", p, [](const plant_sim::TraceRow& r) { return r.x[0]; }, kProfile));
    pos.series.push_back(curve("x1, step law", s, [](const plant_sim::TraceRow& r) { return r.x[0]; }, kStep, true));
    rows[0].push_back(pos);
    Panel err{std::string(names[i]) + ": error to the target", "t [s]", "0.28 m - x1 [mm]", {}};
    err.series.push_back(curve("profile + feedforward", p, [](const plant_sim::TraceRow& r) { return 1e3 * (kTarget - r.x[0]); }, kProfile));
    err.series.push_back(curve("step law", s, [](const plant_sim::TraceRow& r) { return 1e3 * (kTarget - r.x[0]); }, kStep, true));
    rows[1].push_back(err);
    Panel fol{std::string(names[i]) + ": following error of the profile", "t [s]", "r(t) - x1 [um]", {}};
    fol.series.push_back(curve("r(t) - x1", p, [](const plant_sim::TraceRow& r) { return 1e6 * (r.r_m - r.x[0]); }, kProfile));
    rows[2].push_back(fol);
    Panel u{std::string(names[i]) + ": valve command", "t [s]", "u [V]", {}};
    u.series.push_back(curve("profile + feedforward", p, [](const plant_sim::TraceRow& r) { return r.u_v; }, kProfile));
    u.series.push_back(curve("step law (saturates at 10 V)", s, [](const plant_sim::TraceRow& r) { return r.u_v; }, kStep, true));
    rows[3].push_back(u);
  }
  std::vector<Panel> out;
  for (auto& r : rows) out.insert(out.end(), r.begin(), r.end());
  return out;
}

std::string motion_markdown(const MotionRuns& m) {
  const motion::Limits l = motion::default_limits();
  std::string md =
      "\n## Beyond the paper: profiled moves (issue 10)\n\n"
      "S-curve profile at the default limits (v " + f("%.3g", l.velocity_mps) + " m/s, a " +
      f("%.3g", l.accel_mps2) + " m/s^2, j " + f("%.4g", l.jerk_mps3) +
      " m/s^3) with the model-inverse feedforward, against the paper's step law; nominal plant, "
      "observer, Kp = 2500 V/m. Figure: fig25_moves_step_vs_profile.svg.\n\n"
      "| move | law | 2 % settling | overshoot | saturation | peak following error r(t) - x1 |\n"
      "|---|---|---|---|---|---|\n";
  const char* names[2] = {"short 0.275 -> 0.28 m", "long 0.25 -> 0.28 m"};
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < 2; ++k) {
      const Trace& t = k == 0 ? m.step[i] : m.profiled[i];
      const auto s = summary(t, kStarts[i], static_cast<float>(kTarget));
      md += std::string("| ") + names[i] + " | " + (k == 0 ? "step (paper)" : "profile + feedforward") +
            " | " + f("%.0f ms", 1e3 * s.settling_time_s) + " | " + f("%.3f %%", s.overshoot_pct) + " | " +
            f("%.0f ms", 1e3 * s.saturation_time_s) + " | " +
            (k == 0 ? std::string("(a step: ") + f("%.1f mm", 1e3 * s.max_following_error_m) + ")"
                    : f("%.4f mm", 1e3 * s.max_following_error_m)) +
            " |\n";
    }
  }
  md += "\nFollowing error of a 0.25 -> 0.30 m move at the default limits (paced: the generator\n"
        "slows the plan's time in the cruise while the axis lags more than 1.5 mm):\n\n"
        "| plant | peak following error | saturation | 2 % settling | slowest reference speed |\n"
        "|---|---|---|---|---|\n";
  // The reference's slowest speed inside the cruise window of the
  // nominal plan (0.05 .. 0.4 s): the plan's 0.09 m/s unless paced.
  const auto slowest = [](const Trace& t) {
    double v = 1.0;
    for (const auto& r : t.rows)
      if (r.t_s > 0.05 && r.t_s < 0.4 && r.r_v < v) v = r.r_v;
    return v;
  };
  const auto row = [&](const std::string& name, const Trace& t) {
    const auto s = summary(t, 0.25, 0.30f);
    return "| " + name + " | " + f("%.4f mm", 1e3 * s.max_following_error_m) + " | " +
           f("%.0f ms", 1e3 * s.saturation_time_s) + " | " + f("%.0f ms", 1e3 * s.settling_time_s) + " | " +
           f("%.3f m/s", slowest(t)) + " |\n";
  };
  const char* plants[3] = {"nominal", "Kqa x 0.8", "Kqa x 1.2"};
  for (int i = 0; i < 3; ++i) md += row(plants[i], m.follow[i]);
  md += row("Kqa x 0.8, limits derived for Kqa x 0.8 (v " +
                f("%.3g m/s", motion::default_limits({0.008, 180.0, 0.1}).velocity_mps) + ")",
            m.follow_slow);
  md += "\nWith Kqa x 0.8 the valve's full-opening speed is 0.08 m/s, below the default 0.09 m/s: no\n"
        "controller can follow that profile in time. Pacing slows the reference instead (time scale\n"
        "s <= 1, changed only in the cruise), so the lag stays near its 1.2..1.5 mm band at the cost of\n"
        "a longer move; the nominal and the faster plant never lag that much and are never paced.\n";
  return md;
}

}  // namespace aquaservo::aquasim
