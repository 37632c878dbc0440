// Closed-loop numbers of the profiled moves (issue 10): the firmware's
// generator and the model feedforward against the plant simulator.
#include <cmath>
#include <cstdio>

#include "aquaservo/motion/limits.h"
#include "check.h"
#include "sil_helpers.h"

using namespace aquaservo;
using plant_sim::RunSpec;
using plant_sim::SetpointKind;

namespace {

RunSpec move(double start_m, double target_m, double seconds) {
  RunSpec s;
  s.setpoint.kind = SetpointKind::kMove;
  s.setpoint.start_m = start_m;
  s.setpoint.target_m = target_m;
  s.ticks = static_cast<std::int64_t>(std::llround(seconds / core::kControlPeriodS));
  return s;
}

plant_sim::Summary report(const char* name, const RunSpec& spec, const plant_sim::Trace& t) {
  const plant_sim::Summary s = plant_sim::summarize(t, plant_sim::run_targets(spec).start_m);
  std::printf("%-34s settling %.1f ms overshoot %.3f %% saturation %.1f ms peak following error %.4f mm\n",
              name, 1e3 * s.settling_time_s, s.overshoot_pct, 1e3 * s.saturation_time_s,
              1e3 * s.max_following_error_m);
  return s;
}

// Short and long moves of the paper, profiled, against the step law.
void paper_moves() {
  struct Case {
    const char* name;
    double start_m, settling_bound_s;
  };
  // Bounds of issue 10: the step law takes 87 ms and 307 ms.
  for (const Case& c : {Case{"short move, profile + feedforward", 0.275, 0.070},
                        Case{"long move, profile + feedforward", 0.250, 0.345}}) {
    const RunSpec spec = move(c.start_m, 0.280, 0.6);
    const auto s = report(c.name, spec, plant_sim::run_sil(spec));
    CHECK(s.settled);
    CHECK(s.settling_time_s <= c.settling_bound_s);
    CHECK(s.overshoot_pct <= 0.5);
    CHECK(s.saturation_time_s <= 0.005);
  }
}

// The default velocity limit against the valve's full-opening speed.
void default_velocity() {
  const double full_opening = core::kNominalPlant.kqa_mps_per_v * core::kSupplyLimitV;
  CHECK(motion::default_limits().velocity_mps >= 0.9 * full_opening * (1.0 - 1e-7));
}

// Following error of a 50 mm move at the default limits (issue 10: peak
// <= 0.5 mm nominal, <= 2 mm with Kqa +-20 %).
void following_error() {
  double nominal_s = 0.0;
  for (double kqa : {1.0, 0.8, 1.2}) {
    RunSpec spec = move(0.25, 0.30, 1.5);
    spec.scales.kqa = kqa;
    char name[64];
    std::snprintf(name, sizeof name, "0.25 -> 0.30 m, Kqa x %.1f", kqa);
    const plant_sim::Trace t = plant_sim::run_sil(spec);
    const auto s = report(name, spec, t);
    CHECK(s.settled);
    CHECK(std::fabs(s.final_error_m) < 1e-5);
    if (kqa == 1.0) {
      CHECK(s.max_following_error_m <= 0.5e-3);
      nominal_s = s.settling_time_s;
    } else {
      CHECK(s.max_following_error_m <= 2e-3);
    }
    // The reference's speed: the plan's 0.09 m/s unless paced. Kqa x 0.8
    // cannot go 0.09 m/s (its full opening is 0.08 m/s), so the pacing must
    // have slowed the reference below the valve's speed; the nominal and
    // the faster plant are never paced (their reference is the plan's).
    double slowest_cruise = 1.0;
    for (const auto& row : t.rows)
      if (row.t_s > 0.05 && row.t_s < 0.4 && row.r_v < slowest_cruise) slowest_cruise = row.r_v;
    if (kqa < 1.0) {
      CHECK(slowest_cruise < 0.08);
      std::printf("  paced: slowest reference speed in the cruise %.4f m/s, settling %.0f ms later than nominal\n",
                  slowest_cruise, 1e3 * (s.settling_time_s - nominal_s));
    } else {
      CHECK(slowest_cruise >= static_cast<double>(motion::default_limits().velocity_mps) * (1 - 1e-6));
    }
  }
}

// 1 Hz, 10 mm sine around 0.25 m: steady error after the first period.
void sine() {
  RunSpec spec;
  spec.setpoint.kind = SetpointKind::kSine;
  spec.setpoint.start_m = 0.25;
  spec.setpoint.sine_amplitude_m = 0.01;
  spec.setpoint.sine_freq_hz = 1.0;
  spec.ticks = 3000;
  const plant_sim::Trace t = plant_sim::run_sil(spec);
  const double e = plant_sim::max_tracking_error(t, 1.0, 3.0);
  std::printf("1 Hz 10 mm sine: steady error %.4f mm (%.3f %% of the amplitude)\n", 1e3 * e,
              100.0 * e / 0.01);
  CHECK(e <= 0.01 * 0.01);
}

// Feedforward off: a plain step from start/target is the scenario's step,
// bit for bit.
void step_is_the_paper_law() {
  RunSpec scenario;
  scenario.scenario = plant_sim::Scenario::kLong;
  RunSpec step;
  step.setpoint.kind = SetpointKind::kStep;
  step.setpoint.start_m = 0.25;
  step.setpoint.target_m = 0.28;
  CHECK(plant_sim::command_hash(plant_sim::run_sil(scenario)) ==
        plant_sim::command_hash(plant_sim::run_sil(step)));
}

// A sequence: re-targeting mid-move in the loop keeps the reference within
// the limits and ends exactly on the last target.
void sequence() {
  RunSpec spec = move(0.25, 0.30, 1.5);
  spec.setpoint.moves = {{200, 0.26f}, {500, 0.29f}};
  const plant_sim::Trace t = plant_sim::run_sil(spec);
  const motion::Limits l = motion::default_limits();
  int over = 0;
  for (std::size_t i = 1; i < t.rows.size(); ++i) {
    const auto& a = t.rows[i - 1];
    const auto& b = t.rows[i];
    if (std::fabs(b.r_v) > l.velocity_mps * (1 + 1e-5) || std::fabs(b.r_a) > l.accel_mps2 * (1 + 1e-5))
      ++over;
    if (std::fabs(b.r_v - a.r_v) > l.accel_mps2 * 1e-3 * (1 + 1e-5) + 1e-6) ++over;
    if (std::fabs(b.r_a - a.r_a) > l.jerk_mps3 * 1e-3 * (1 + 1e-5) + 1e-4) ++over;
  }
  CHECK(over == 0);
  CHECK(t.rows.back().r_m == static_cast<double>(0.29f));
  const auto s = report("sequence 0.25 -> 0.30/0.26/0.29", spec, t);
  CHECK(s.settled);
  CHECK(std::fabs(s.final_error_m) < 1e-5);
}

}  // namespace

int main() {
  default_velocity();
  paper_moves();
  following_error();
  sine();
  step_is_the_paper_law();
  sequence();
  return test::finish("test_motion_sil");
}
