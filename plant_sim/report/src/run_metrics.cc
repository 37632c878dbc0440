// run_metrics(): which figures a run gets, from its RunSpec. The figures
// themselves are move_metrics.h's; the text and JSON forms are in
// run_metrics_report.cc.
#include "aquaservo/plant_sim/run_metrics.h"

#include <cmath>
#include <cstdio>

#include "aquaservo/hal/converters.h"
#include "aquaservo/params/axis.h"
#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/plant_sim/sensors.h"
#include "aquaservo/plant_sim/valve_activity.h"
#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/fault_code.h"

namespace aquaservo::plant_sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The DAC codes the loop writes for a saturated command, each direction:
// the controller saturates at its limit_v (valve.supply_limit_v of a
// parameter set, else the card's 10 V), then valve_out() scales by the
// direction compensation and the wiring sign, then the DAC rounds and
// clamps (control_loop.h). Float arithmetic as the loop's.
void saturated_codes(const RunSpec& spec, double& limit_v, std::int32_t& lo, std::int32_t& hi) {
  float limit = static_cast<float>(core::kSupplyLimitV);
  float extend = 1.0f, retract = 1.0f, sign = 1.0f;
  if (spec.axis) {
    const params::Applied a = params::apply(*spec.axis, controller_config(spec));
    if (a.check.ok()) {
      limit = a.gains.limit_v;
      extend = a.axis.valve_extend_scale;
      retract = a.axis.valve_retract_scale;
      sign = a.axis.valve_sign;
    }
  }
  limit_v = static_cast<double>(limit);
  const hal::DacScale dac = dac_scale_for(spec.converters);
  const std::int32_t up = hal::volts_to_counts(sign * (limit * extend), dac);
  const std::int32_t down = hal::volts_to_counts(sign * (-limit * retract), dac);
  lo = up < down ? up : down;
  hi = up < down ? down : up;
}

// Whether the estimator ran in row k: every row of an unsupervised run;
// in a supervised run the rows the supervisor drove the valve (HOLD,
// ACTIVE, FAULT_HOLD, and FAULT_REACTION under a HOLD reaction): before
// the first of them the estimate is the observer's zero state, after a
// DISABLE reaction it is frozen.
struct EstimatorRows {
  const RunSpec& spec;
  bool hold_reaction = false;
  bool ran(const TraceRow& r) {
    if (!spec.supervised) return true;
    if (r.fault_taken != 0) {
      const auto code = static_cast<supervisor::FaultCode>(r.fault_taken);
      hold_reaction = spec.supervisor.monitors[static_cast<std::size_t>(supervisor::monitor_of(code))].reaction ==
                      supervisor::Reaction::kHold;
    }
    const auto s = static_cast<supervisor::DeviceState>(r.state);
    return supervisor::drives_valve(s) || (s == supervisor::DeviceState::kFaultReaction && hold_reaction);
  }
};

void estimation(const RunSpec& spec, const Trace& trace, RunMetrics& m) {
  EstimatorRows rows{spec};
  for (const TraceRow& r : trace.rows) {
    if (!rows.ran(r)) continue;
    if (std::isnan(m.est_from_s)) m.est_from_s = r.t_s;
    m.max_position_est_error_m = std::fmax(m.max_position_est_error_m, std::fabs(r.x[0] - r.xh[0]));
    const double ev = std::fabs(r.x[1] - r.xh[1]);
    m.max_velocity_est_error_mps = std::fmax(m.max_velocity_est_error_mps, ev);
    m.iae_velocity_est_m += ev * core::kControlPeriodS;
  }
}

// One MoveMetrics per segment of [0, end_row).
void moves(const RunSpec& spec, const Trace& trace, std::size_t end_row, RunMetrics& m) {
  const std::vector<MoveSegment> seg = move_segments(spec);
  for (std::size_t i = 0; i < seg.size() && seg[i].first_row < end_row; ++i) {
    const std::size_t last = i + 1 < seg.size() && seg[i + 1].first_row < end_row ? seg[i + 1].first_row : end_row;
    const double start = i == 0 ? run_targets(spec).start_m : trace.rows[seg[i].first_row].x[0];
    m.moves.push_back(move_metrics(trace, {seg[i].first_row, last}, start, seg[i].target_m));
  }
}

void tracking(const RunSpec& spec, const Trace& trace, RunMetrics& m) {
  const SetpointSpec& sp = spec.setpoint;
  RowRange rows{0, trace.rows.size()};
  if (sp.kind == SetpointKind::kSine) {
    const int skip = sine_skip_periods(sp.sine_freq_hz);
    rows = whole_periods(trace, sp.sine_freq_hz, skip);
    m.sine.freq_hz = sp.sine_freq_hz;
    m.sine.skipped_periods = skip;
    const double w = 2.0 * kPi * sp.sine_freq_hz;
    const SineFit r = fit_sine(trace, rows, w, false);
    const SineFit x = fit_sine(trace, rows, w, true);
    m.sine.valid = rows.last > rows.first && r.ok && x.ok && r.amplitude > 0.0;
    if (m.sine.valid) {
      m.sine.periods = std::round((trace.rows[rows.last - 1].t_s - trace.rows[rows.first].t_s +
                                   core::kControlPeriodS) * sp.sine_freq_hz);
      m.sine.amplitude_ratio = x.amplitude / r.amplitude;
      double lag = (r.phase_rad - x.phase_rad) * 180.0 / kPi;
      while (lag > 180.0) lag -= 360.0;
      while (lag <= -180.0) lag += 360.0;
      m.sine.phase_lag_deg = lag;
    } else {
      char w_line[160];
      std::snprintf(w_line, sizeof w_line,
                    "the run holds less than %d whole periods of the %.6g Hz sine (the first %d cut): "
                    "no amplitude ratio or phase",
                    skip + 1, sp.sine_freq_hz, skip);
      m.warnings.emplace_back(w_line);
      // The tracking error still skips the start-up, to the run's end.
      rows.first = static_cast<std::size_t>(std::ceil(skip / (sp.sine_freq_hz * core::kControlPeriodS) - 1e-9));
      rows.last = trace.rows.size();
    }
  } else {
    const double from = (sp.trajectory.empty() ? 0.0 : sp.trajectory.front().t_s) + kStartupS;
    while (rows.first < rows.last && trace.rows[rows.first].t_s < from - 1e-9) ++rows.first;
    if (rows.first == rows.last) m.warnings.emplace_back("the run ends within the trajectory's start-up cut: no tracking figures");
  }
  m.tracking = tracking_metrics(trace, rows);
}

void fault(const RunSpec& spec, const Trace& trace, RunMetrics& m) {
  const FaultOutcome o = evaluate_fault_run(spec, trace);
  FaultMetrics& f = m.fault;
  f.fault = std::string(fault_name(o.kind));
  f.inject_s = periods_s(static_cast<std::size_t>(o.inject_tick));
  f.detected = o.detected;
  f.fault_code = o.fault_code;
  f.reaction_hold = o.reaction == static_cast<std::uint8_t>(supervisor::Reaction::kHold);
  f.final_state = o.final_state;
  std::size_t detect_row = trace.rows.size();
  if (o.detected) {
    for (std::size_t k = static_cast<std::size_t>(o.inject_tick); k < trace.rows.size(); ++k)
      if (trace.rows[k].fault_taken != 0) {
        detect_row = k;
        break;
      }
    f.detect_s = trace.rows[detect_row].t_s;
    f.latency_s = periods_s(detect_row - static_cast<std::size_t>(o.inject_tick));
    f.travel_after_detection_m = 0.0;
    for (std::size_t k = detect_row; k < trace.rows.size(); ++k)
      f.travel_after_detection_m =
          std::fmax(f.travel_after_detection_m, std::fabs(trace.rows[k].x[0] - trace.rows[detect_row].x[0]));
  } else {
    m.warnings.emplace_back("the injected " + f.fault + " was not detected by the end of the run");
  }
  const TraceRow& last = trace.rows.back();
  f.rest_position_m = last.x[0];
  f.rest_error_m = m.target_m - last.x[0];
  f.at_rest = trace.rows.size() >= kRestRows;
  for (std::size_t k = trace.rows.size() - (f.at_rest ? kRestRows : 0); k < trace.rows.size(); ++k)
    if (std::fabs(trace.rows[k].x[1]) >= kRestSpeedMps) f.at_rest = false;
  if (!f.at_rest) m.warnings.emplace_back("the axis was still moving at the end of the run");
}

}  // namespace

std::vector<MoveSegment> move_segments(const RunSpec& spec) {
  // Every target as the firmware is given it: a float (the setpoint of
  // controller_config(), move_to(), the master's heartbeat).
  const auto fw = [](double v) { return static_cast<double>(static_cast<float>(v)); };
  const SetpointSpec& sp = spec.setpoint;
  std::vector<MoveSegment> seg;
  if (sp.kind == SetpointKind::kMove) {
    seg.push_back({0, fw(sp.target_m)});
    for (const TimedMove& t : sp.moves) seg.push_back({static_cast<std::size_t>(t.at_tick), t.target_m});
    return seg;
  }
  seg.push_back({0, fw(run_targets(spec).setpoint_m)});
  if (!spec.supervised) return seg;
  if (!spec.master_script.empty()) {
    // The script's setpoints: the first from row 0 (nothing moves before
    // it), then each step that changes it.
    seg = {{0, static_cast<double>(spec.master_script.front().setpoint_m)}};
    for (const MasterStep& s : spec.master_script)
      if (static_cast<double>(s.setpoint_m) != seg.back().target_m)
        seg.push_back({static_cast<std::size_t>(s.from_tick), static_cast<double>(s.setpoint_m)});
  } else if (spec.return_tick >= 0) {
    seg.push_back({static_cast<std::size_t>(spec.return_tick), fw(run_targets(spec).start_m)});
  }
  return seg;
}

RunMetrics run_metrics(const RunSpec& spec, const Trace& trace) {
  RunMetrics m;
  if (trace.rows.empty()) return m;
  const SetpointKind k = spec.setpoint.kind;
  m.kind = !spec.faults.empty() ? RunKind::kFault
           : k == SetpointKind::kSine || k == SetpointKind::kTrajectory ? RunKind::kTracking
                                                                        : RunKind::kMove;
  m.profiled = k == SetpointKind::kMove;
  const std::vector<MoveSegment> seg = move_segments(spec);
  m.target_m = m.kind == RunKind::kTracking ? static_cast<double>(static_cast<float>(run_targets(spec).setpoint_m))
                                             : seg.back().target_m;
  m.final_error_m = m.target_m - trace.rows.back().x[0];
  std::int32_t lo = 0, hi = 0;
  saturated_codes(spec, m.valve_limit_v, lo, hi);
  m.saturation_time_s = saturated_time_s(trace, lo, hi);
  estimation(spec, trace, m);
  switch (m.kind) {
    case RunKind::kMove: {
      moves(spec, trace, trace.rows.size(), m);
      const MoveMetrics& last = m.moves.back();
      m.settled = last.settled;
      Summary s{};
      s.settled = last.settled;
      s.settling_time_s = last.settled ? trace.rows[last.settle_row].t_s : NAN;
      m.activity = valve_activity(trace, activity_window_start(trace, s));
      m.activity_valid = true;
      if (!last.settled) {
        char w[200];
        std::snprintf(w, sizeof w,
                      "the run ended at %.4f s before the move to %.6g m settled: x1 %.6g m, %.3e m from the "
                      "target (band %.1e m); lengthen --duration",
                      last.to_s, last.target_m, trace.rows.back().x[0], last.final_error_m, last.band_m);
        m.warnings.emplace_back(w);
      }
      break;
    }
    case RunKind::kTracking: tracking(spec, trace, m); break;
    case RunKind::kFault: {
      const std::int64_t inject = spec.faults.front().tick();
      const std::size_t cut = inject < 0 ? 0 : static_cast<std::size_t>(inject);
      moves(spec, trace, cut < trace.rows.size() ? cut : trace.rows.size(), m);
      fault(spec, trace, m);
      break;
    }
  }
  return m;
}

}  // namespace aquaservo::plant_sim
