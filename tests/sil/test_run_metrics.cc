// run_metrics() against the CSV it judges (issue 17): every figure is
// recomputed here from the written CSV text with an independent method, or
// held to a stated physical bound.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/run_metrics.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/supervisor/device_state.h"
#include "check.h"

namespace {

using namespace aquaservo;
using plant_sim::RunMetrics;
using plant_sim::RunSpec;
using plant_sim::Trace;

constexpr double kPi = 3.14159265358979323846;

// The CSV's rows as numbers, parsed from the text write_csv() produced
// (columns t,r,y,x1,...: whatever follows u is kept too); the firmware's
// float columns (r, y, xh) read as float, as the CSV's readers do.
std::vector<std::vector<double>> csv_rows(const Trace& t) {
  std::ostringstream out;
  plant_sim::write_csv(out, t);
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream cells(line);
    std::string cell;
    for (std::size_t c = 0; std::getline(cells, cell, ','); ++c)
      v.push_back(c < 10 && plant_sim::kCsvFloatColumn[c] ? static_cast<double>(std::stof(cell)) : std::stod(cell));
    rows.push_back(v);
  }
  return rows;
}
constexpr int kT = 0, kR = 1, kX1 = 3;

RunSpec move_spec(double start_m, double target_m, std::int64_t ticks) {
  RunSpec s;
  s.setpoint.kind = plant_sim::SetpointKind::kMove;
  s.setpoint.start_m = start_m;
  s.setpoint.target_m = target_m;
  s.ticks = ticks;
  return s;
}

// The heavier cylinder: `run --params heavy.txt --start 0.1
// --target 0.3 --duration 5`. wn 40 rad/s (about 20x the moving mass)
// arrives and settles; with the valve's Kqa also 0.004 m/(s V) the paced
// reference has not arrived by 5 s.
void heavy_cylinder() {
  for (const double kqa : {0.01, 0.004}) {
    RunSpec spec = move_spec(0.1, 0.3, 5000);
    params::ParamSet p{};
    p.plant_wn_rad_s = 40.0;
    p.plant_kqa_m_per_s_per_v = kqa;
    spec.axis = p;
    const Trace t = plant_sim::run_sil(spec);
    const RunMetrics m = plant_sim::run_metrics(spec, t);
    const auto rows = csv_rows(t);
    const auto& last = rows.back();
    CHECK_NEAR(m.final_error_m, 0.3 - last[kX1], 1e-6);
    CHECK(m.moves.size() == 1 && m.target_m == static_cast<double>(0.3f));
    const double band = 0.02 * 0.2;
    const bool arrived = std::fabs(0.3 - last[kX1]) <= band;
    CHECK(m.settled == arrived);
    CHECK(m.warnings.empty() == arrived);
    if (kqa == 0.01) {
      CHECK(arrived);
    } else {
      // The reference itself is still short of the target: the move is
      // flagged, whatever r - x1 says.
      CHECK(!arrived && last[kR] < 0.3 - band && !m.settled && !m.warnings.empty());
      CHECK(std::fabs(last[kR] - last[kX1]) < 0.01);  // close to r, far from the target
    }
  }
}

// Every fault kind of the campaign, each step: the final error is the
// last row's target - x1 (the campaign's master returns to the start at
// tick 300, so that is the final target), and r stays the reference the
// controller was given.
void faults() {
  for (const plant_sim::FaultKind k : plant_sim::kAllFaultKinds)
    for (const plant_sim::Scenario s : {plant_sim::Scenario::kShort, plant_sim::Scenario::kLong})
      for (const bool campaign : {true, false}) {
        RunSpec spec = plant_sim::campaign_spec(k, s, 0.1);
        if (!campaign) spec.return_tick = -1;  // `aquasim run --fault`: no return move
        const Trace t = plant_sim::run_sil(spec);
        const RunMetrics m = plant_sim::run_metrics(spec, t);
        const auto rows = csv_rows(t);
        const plant_sim::StepTargets tg = plant_sim::targets(s);
        const double target = static_cast<float>(campaign ? tg.start_m : tg.setpoint_m);
        CHECK(m.kind == plant_sim::RunKind::kFault && m.target_m == target);
        CHECK_NEAR(m.final_error_m, target - rows.back()[kX1], 1e-6);
        CHECK_NEAR(m.fault.rest_error_m, target - rows.back()[kX1], 1e-6);
        CHECK_NEAR(m.fault.inject_s, 0.1, 1e-12);
        // r on every undriven row after the first driven one is the last
        // driven row's r: never the measured position it froze at.
        std::size_t driven = 0;
        bool any = false;
        for (std::size_t i = 0; i < t.rows.size(); ++i) {
          const auto st = static_cast<supervisor::DeviceState>(t.rows[i].state);
          const bool drove = supervisor::drives_valve(st) || st == supervisor::DeviceState::kFaultReaction;
          if (drove) {
            driven = i, any = true;
          } else if (any && rows[i][kR] != rows[driven][kR]) {
            CHECK(rows[i][kR] == rows[driven][kR]);
            break;
          }
        }
        // A DISABLE reaction leaves r at a setpoint the master sent.
        if (m.fault.detected && !m.fault.reaction_hold) {
          const double r = rows.back()[kR];
          CHECK(r == static_cast<double>(static_cast<float>(tg.setpoint_m)) ||
                r == static_cast<double>(static_cast<float>(tg.start_m)));
        }
      }
}

// A 1 Hz, 10 mm sine with feedforward: the reported amplitude ratio and
// phase lag against a projection of the CSV onto sin and cos over the same
// whole periods (orthogonal over whole periods of uniform samples).
void sine() {
  RunSpec spec;
  spec.setpoint.kind = plant_sim::SetpointKind::kSine;
  spec.setpoint.start_m = 0.25;
  spec.setpoint.sine_amplitude_m = 0.01;
  spec.setpoint.sine_freq_hz = 1.0;
  spec.ticks = 3000;
  const Trace t = plant_sim::run_sil(spec);
  const RunMetrics m = plant_sim::run_metrics(spec, t);
  const auto rows = csv_rows(t);
  // The first full period is cut: rows 1000..2999, two whole periods.
  double sx = 0, cx = 0, sr = 0, cr = 0, mx = 0, mr = 0;
  const int n = 2000;
  for (int i = 1000; i < 1000 + n; ++i) mx += rows[i][kX1] / n, mr += rows[i][kR] / n;
  for (int i = 1000; i < 1000 + n; ++i) {
    const double w = 2.0 * kPi * rows[i][kT];
    sx += (rows[i][kX1] - mx) * std::sin(w), cx += (rows[i][kX1] - mx) * std::cos(w);
    sr += (rows[i][kR] - mr) * std::sin(w), cr += (rows[i][kR] - mr) * std::cos(w);
  }
  const double ratio = std::hypot(sx, cx) / std::hypot(sr, cr);
  const double lag_deg = (std::atan2(cr, sr) - std::atan2(cx, sx)) * 180.0 / kPi;
  CHECK(m.kind == plant_sim::RunKind::kTracking && m.sine.valid && m.sine.periods == 2.0);
  CHECK_REL(m.sine.amplitude_ratio, ratio, 1e-3);
  CHECK_NEAR(m.sine.phase_lag_deg, lag_deg, 0.1);
  // Feedforward tracking: within 1 % and 1 degree (measured 0.99995, -0.001 deg).
  CHECK_NEAR(m.sine.amplitude_ratio, 1.0, 0.01);
  CHECK_NEAR(m.sine.phase_lag_deg, 0.0, 1.0);
  CHECK_NEAR(m.tracking.from_s, 1.0, 1e-12);
  CHECK(m.moves.empty() && m.warnings.empty() && !m.activity_valid);
  // Tracking error after the cut is micrometres (the start-up is not in it).
  double peak = 0;
  for (int i = 1000; i < 1000 + n; ++i) peak = std::fmax(peak, std::fabs(rows[i][kR] - rows[i][kX1]));
  CHECK_NEAR(m.tracking.peak_error_m, peak, 1e-12);
  CHECK(m.tracking.peak_error_m < 1e-5);
  std::printf("sine: ratio %.6f (CSV %.6f), lag %.4f deg (CSV %.4f)\n", m.sine.amplitude_ratio, ratio,
              m.sine.phase_lag_deg, lag_deg);
}

// `--target 0.30 --then 0.4:0.27`: each segment judged on its own. The
// S-curve reference does not pass its target, so x1 can pass it by at most
// the peak following error: overshoot <= 100 x peak following / size, and
// the profile keeps that under 0.1 % (4 um of 30 mm).
void retargeted() {
  RunSpec spec = move_spec(0.25, 0.30, 1500);
  spec.setpoint.moves = {{400, 0.27f}};
  const Trace t = plant_sim::run_sil(spec);
  const RunMetrics m = plant_sim::run_metrics(spec, t);
  CHECK(m.moves.size() == 2);
  if (m.moves.size() != 2) return;
  for (const plant_sim::MoveMetrics& v : m.moves) {
    const double size = std::fabs(v.target_m - v.start_m);
    CHECK(v.overshoot_pct <= 100.0 * v.peak_following_m / size + 1e-9);
    CHECK(v.overshoot_pct < 0.1);
  }
  CHECK(!m.moves[0].settled);  // re-targeted at 0.4 s, before the 0.553 s it needs
  CHECK(m.moves[1].settled && m.settled && m.moves[1].from_s == 0.4);
  CHECK_NEAR(m.moves[1].start_m, t.rows[400].x[0], 0.0);
  CHECK_NEAR(m.final_error_m, static_cast<double>(0.27f) - t.rows.back().x[0], 0.0);
}

// Estimation error from the first tick the estimator ran: a supervised run
// drives (and steps the observer) from tick 1; row 0 holds the observer's
// zero state, 0.275 m from the piston.
void estimator_start() {
  RunSpec spec;
  spec.supervised = true;
  const Trace t = plant_sim::run_sil(spec);
  const RunMetrics m = plant_sim::run_metrics(spec, t);
  CHECK(t.rows[0].xh[0] == 0.0 && t.rows[0].state == static_cast<std::uint8_t>(supervisor::DeviceState::kDisabled));
  CHECK_NEAR(m.est_from_s, 0.001, 1e-12);
  double e = 0;
  for (std::size_t i = 1; i < t.rows.size(); ++i) e = std::fmax(e, std::fabs(t.rows[i].x[0] - t.rows[i].xh[0]));
  CHECK_NEAR(m.max_position_est_error_m, e, 0.0);
  CHECK(m.max_position_est_error_m < 1e-6);  // the observer starts at the first reading
  RunSpec plain;
  const RunMetrics u = plant_sim::run_metrics(plain, plant_sim::run_sil(plain));
  CHECK(u.est_from_s == 0.0);
}

// Saturation at a parameter set's reduced valve.supply_limit_v (6 V): the
// card's 10 V is never reached, the command sits at 6 V.
void reduced_limit() {
  RunSpec spec;
  spec.scenario = plant_sim::Scenario::kLong;
  params::ParamSet p{};
  p.valve_supply_limit_v = 6.0;
  spec.axis = p;
  const Trace t = plant_sim::run_sil(spec);
  const RunMetrics m = plant_sim::run_metrics(spec, t);
  int at_limit = 0;
  for (const auto& row : csv_rows(t)) at_limit += std::fabs(row[9]) >= 6.0 - 1e-6 ? 1 : 0;
  CHECK(at_limit > 100);
  CHECK_NEAR(m.saturation_time_s, at_limit * 1e-3, 1e-9);
  CHECK(m.valve_limit_v == 6.0);
}

// A direction scale: with valve.extend_retract_ratio 1.219 the loop
// writes a saturated extend command as 10 x (1 + r) / (2 r) = 9.10 V, never
// the card's 10 V; the issue counted 280 such ticks on the nonlinear long
// step, the old |u| >= 10 V test none.
void direction_scale() {
  RunSpec spec;
  spec.scenario = plant_sim::Scenario::kLong;
  spec.plant = plant_sim::PlantKind::kNonlinear;
  params::ParamSet p{};
  p.valve_extend_retract_ratio = 1.219;
  spec.axis = p;
  const Trace t = plant_sim::run_sil(spec);
  const RunMetrics m = plant_sim::run_metrics(spec, t);
  const double extend_v = 10.0 * (1.0 + 1.219) / (2.0 * 1.219);
  int at_extend = 0;
  for (const auto& row : csv_rows(t)) at_extend += std::fabs(row[9] - extend_v) < 1e-5 ? 1 : 0;
  CHECK(at_extend > 250);
  CHECK(m.saturation_time_s >= at_extend * 1e-3 - 1e-9);
  CHECK(plant_sim::summarize(t, 0.25).saturation_time_s == 0.0);
}

// A recorded trajectory is judged from 0.1 s after its first row.
void trajectory() {
  RunSpec spec;
  spec.setpoint.kind = plant_sim::SetpointKind::kTrajectory;
  spec.setpoint.start_m = 0.25;
  spec.setpoint.trajectory = {{0.2, 0.25}, {0.7, 0.27}, {1.0, 0.27}};
  spec.ticks = 1200;
  const Trace t = plant_sim::run_sil(spec);
  const RunMetrics m = plant_sim::run_metrics(spec, t);
  CHECK(m.kind == plant_sim::RunKind::kTracking && m.sine.freq_hz == 0.0);
  CHECK_NEAR(m.tracking.from_s, 0.3, 1e-12);
  double peak = 0, sq = 0;
  int n = 0;
  for (const auto& row : csv_rows(t)) {
    if (row[kT] < 0.3 - 1e-9) continue;
    const double e = row[kR] - row[kX1];
    peak = std::fmax(peak, std::fabs(e));
    sq += e * e;
    ++n;
  }
  CHECK_NEAR(m.tracking.peak_error_m, peak, 1e-12);
  CHECK_REL(m.tracking.rms_error_m, std::sqrt(sq / n), 1e-9);
}

}  // namespace

int main() {
  heavy_cylinder();
  faults();
  sine();
  retargeted();
  estimator_start();
  reduced_limit();
  direction_scale();
  trajectory();
  return aquaservo::test::finish("test_run_metrics");
}
