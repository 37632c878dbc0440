#include "setpoint_flags.h"

#include "aquaservo/cli/numbers.h"
#include "aquaservo/params/field_table.h"

namespace aquaservo::aquasim {
namespace {

using cli::Flag;
using R = motion::LimitRanges;

// The widest position the field table lets a stroke reach, metres (-2..2):
// what a position flag accepts at parse time. The parameter set's soft
// limits, known once the whole line is, are checked in finish_setpoint().
const double kLowestM = params::kFields[params::find_field("stroke.min_m")].min;
const double kHighestM = params::kFields[params::find_field("stroke.max_m")].max;
const std::string kSoftHelp = "inside limits.soft_min_m..soft_max_m of the parameter set (default 0 to 0.5 m)";

// "A:B" split at the one colon into two plain decimal numbers.
bool pair_of(const std::string& v, double& a, double& b) {
  const std::size_t colon = v.find(':');
  if (colon == std::string::npos || v.find(':', colon + 1) != std::string::npos) return false;
  const auto x = cli::decimal(v.substr(0, colon));
  const auto y = cli::decimal(v.substr(colon + 1));
  if (!x || !y) return false;
  a = *x;
  b = *y;
  return true;
}

Flag pair_flag(std::string name, std::string value, std::string accepts, std::string help,
               std::function<bool(double, double)> store) {
  Flag f;
  f.name = std::move(name);
  f.value = std::move(value);
  f.fallback = "none";
  f.accepts = std::move(accepts);
  f.help = std::move(help);
  f.kind = cli::Kind::kText;
  f.apply = [store = std::move(store)](const Flag& self, const std::string& v) {
    double a = 0.0, b = 0.0;
    if (!pair_of(v, a, b) || !store(a, b)) cli::refuse(self, v);
  };
  return f;
}

void refuse_line(const std::string& why) { throw cli::UsageError(why); }

}  // namespace

std::vector<Flag> setpoint_flags(RunOptions& o) {
  plant_sim::SetpointSpec& s = o.spec.setpoint;
  motion::Limits& lim = s.limits;
  return {
      cli::number("--start", "M", "m", s.start_m, kLowestM, kHighestM,
                  "start position, plant at rest (with --target, --sine); " + kSoftHelp)
          .also([&o] { o.start_given = true; }),
      cli::number("--target", "M", "m", s.target_m, kLowestM, kHighestM,
                  "move from --start to here: S-curve profile + feedforward (see --profile); " + kSoftHelp)
          .also([&o] { o.target_given = true; })
          .defaults_to("none"),
      cli::choice_flag("--profile", {"s-curve", "step"}, 0,
                       "with --target: the firmware's S-curve + feedforward, or the paper's plain step",
                       [&o](int i) { o.profile_step = i == 1; }),
      cli::number("--max-velocity", "MPS", "m/s", lim.velocity_mps, R::kMinVelocityMps, R::kMaxVelocityMps,
                  "profile velocity limit (default 0.9 Kqa 10 V)"),
      cli::number("--max-accel", "MPS2", "m/s^2", lim.accel_mps2, R::kMinAccelMps2, R::kMaxAccelMps2,
                  "profile acceleration limit (default 0.5 Kqa 10 V wn)"),
      cli::number("--max-jerk", "MPS3", "m/s^3", lim.jerk_mps3, R::kMinJerkMps3, R::kMaxJerkMps3,
                  "profile jerk limit (default 0.5 Kqa 10 V wn^2)"),
      pair_flag("--then", "T_S:M", "T_S in (0, 60] s, M in [-2, 2] m",
                "with --target: at time T_S re-target the running profile to M (repeatable, ascending); M " +
                    kSoftHelp,
                [&o](double t, double m) {
                  if (!(t > 0.0 && t <= 60.0) || !(m >= kLowestM && m <= kHighestM))
                    return false;
                  o.then.emplace_back(t, static_cast<float>(m));
                  return true;
                })
          .repeats(),
      pair_flag("--sine", "AMPLITUDE_M:FREQ_HZ", "AMPLITUDE_M in (0, 2] m, FREQ_HZ in (0, 50] Hz",
                "reference --start + A sin(2 pi f t), with feedforward; --start +- A " + kSoftHelp,
                [&o](double a, double f) {
                  if (!(a > 0.0 && a <= 2.0) || !(f > 0.0 && f <= 50.0)) return false;
                  o.spec.setpoint.sine_amplitude_m = a;
                  o.spec.setpoint.sine_freq_hz = f;
                  o.sine_given = true;
                  return true;
                }),
      cli::text("--trajectory", "FILE.csv", o.trajectory_path,
                "t_s,r_m rows, or a CSV whose header names t and r (a run's): finite, t >= 0 increasing, r " +
                    kSoftHelp,
                "follow the recorded reference (linear between rows), with feedforward", nullptr),
  };
}

void finish_setpoint(RunOptions& o, double soft_min_m, double soft_max_m) {
  plant_sim::SetpointSpec& s = o.spec.setpoint;
  const auto inside = [&](double x) { return x >= soft_min_m && x <= soft_max_m; };
  const std::string limits = "limits.soft_min_m..soft_max_m [" + cli::shortest(soft_min_m) + ", " +
                             cli::shortest(soft_max_m) + "] m of the parameter set";
  const auto check = [&](bool given, const char* flag, double x) {
    if (given && !inside(x))
      refuse_line(std::string(flag) + ": " + cli::shortest(x) + " m lies outside " + limits);
  };
  const int sources = int(o.scenario_given) + int(o.target_given) + int(o.sine_given) +
                      int(!o.trajectory_path.empty());
  if (sources > 1)
    refuse_line("run: give at most one setpoint source: --scenario short|long, --target M, "
                "--sine A:F or --trajectory FILE.csv (none: --scenario short)");
  const bool moving = o.target_given && !o.profile_step;
  if (o.start_given && !o.target_given && !o.sine_given)
    refuse_line("--start: only with --target or --sine (a scenario or a trajectory sets its own start)");
  if (!o.then.empty() && !moving) refuse_line("--then: only with --target and the s-curve profile");
  const motion::Limits d = motion::default_limits();
  const bool limits_changed = s.limits.velocity_mps != d.velocity_mps ||
                              s.limits.accel_mps2 != d.accel_mps2 || s.limits.jerk_mps3 != d.jerk_mps3;
  if (limits_changed && !moving)
    refuse_line("--max-velocity/--max-accel/--max-jerk: only with --target and the s-curve profile");
  check(o.start_given, "--start", s.start_m);
  check(o.target_given, "--target", s.target_m);
  for (const auto& tm : o.then) check(true, "--then", tm.second);
  check(o.spec.controller.observer_x0_given, "--observer-x0", o.spec.controller.observer_x0_m);
  if (sources == 0 || o.scenario_given) {  // none given: the scenario flag's default, short
    s.kind = plant_sim::SetpointKind::kScenario;
  } else if (o.target_given) {
    s.kind = o.profile_step ? plant_sim::SetpointKind::kStep : plant_sim::SetpointKind::kMove;
    double last = 0.0;
    for (const auto& [t, m] : o.then) {
      if (!(t > last)) refuse_line("--then: times must be strictly increasing");
      if (t >= o.duration_s) refuse_line("--then: time " + cli::shortest(t) + " s is not inside --duration");
      last = t;
      s.moves.push_back({static_cast<std::int64_t>(t / core::kControlPeriodS + 0.5), m});
    }
  } else if (o.sine_given) {
    s.kind = plant_sim::SetpointKind::kSine;
    if (!inside(s.start_m - s.sine_amplitude_m) || !inside(s.start_m + s.sine_amplitude_m))
      refuse_line("--sine: --start +- amplitude leaves the stroke's " + limits);
  } else {
    s.kind = plant_sim::SetpointKind::kTrajectory;
    std::string err;
    if (!plant_sim::load_trajectory(o.trajectory_path, soft_min_m, soft_max_m, s.trajectory, err))
      refuse_line("--trajectory: " + err);
    s.start_m = s.trajectory.front().r_m;
  }
}

const char* setpoint_notes() {
  return "setpoint sources (at most one; none given: --scenario short):\n"
         "  --scenario short|long   the paper's plain steps (paper law, no feedforward)\n"
         "  --start M --target M    a move: S-curve profile + feedforward on the firmware (--profile step: plain step),\n"
         "                          re-targeted with --then T_S:M (repeatable)\n"
         "  --sine A:F               --start + A sin(2 pi F t), streamed with feedforward (SIL only)\n"
         "  --trajectory FILE.csv    t_s,r_m rows, linear between rows, streamed with feedforward (SIL only)\n"
         "CSV columns: t,r,y,x1,x2,x3,xh1,xh2,xh3,u; for a move, sine or trajectory also rv,ra (reference\n"
         "velocity and acceleration at the tick); supervised (--supervise, --fault) also state,status,fault\n"
         "(device state, status word, fault code taken); readers take columns by name (docs/design.md).";
}

}  // namespace aquaservo::aquasim
