#include "aquaservo/plant_sim/fault_sweep.h"

#include "aquaservo/core/gains.h"
#include "aquaservo/plant_sim/noise.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/supervisor/fault_code.h"

namespace aquaservo::plant_sim {

namespace {

constexpr FaultKind kSweepKinds[] = {FaultKind::kStuck, FaultKind::kOffset, FaultKind::kValveStuck,
                                     FaultKind::kLoadJam};

// Ticks each run goes on after the injection: the jam's 200 ms bound and
// room for the piston to stop.
constexpr std::int64_t kTailTicks = 250;

// A stuck reading or a jam is observable once the command has asked for
// this much travel since the injection (Kqa x the integral of u: what a
// healthy axis would have moved; a command that only jitters around zero
// asks for none), or (stuck) the true piston has moved this far from
// where the reading froze: 0.5 mm, the frozen-sensor threshold 0.4 mm
// and 0.1 mm more.
constexpr double kCommandedTravelM = 5.0e-4;
constexpr std::int64_t kJamWindowTicks = 50;

// The compiled-in axis: end stops 0 and 0.5 m, soft limits 2 mm inside.
constexpr double kSoftMinM = 0.002, kSoftMaxM = 0.498, kEndM = 0.5;

}  // namespace

std::int64_t sweep_latency_bound(FaultKind k) { return k == FaultKind::kLoadJam ? 200 : 20; }

RunSpec fault_sweep_spec(std::uint64_t seed) {
  GaussianNoise draw(seed * 7919u + 17u);
  const auto pick = [&draw](int n) { return draw_index(draw, n); };
  RunSpec spec{};
  spec.supervised = true;
  spec.fault_seed = seed;
  spec.converters.seed = seed;
  spec.converters.noise_std_m = 10.0e-6 * draw.uniform();
  switch (pick(4)) {  // every estimator, both observer gains
    case 0: break;    // observer, pole placement (the paper's)
    case 1:
      spec.controller.observer_gain = core::ObserverGain::kKalman;
      spec.controller.design_noise_std_m =
          static_cast<float>(spec.converters.noise_std_m > 1e-6 ? spec.converters.noise_std_m : 1e-6);
      break;
    case 2: spec.controller.estimator = core::Estimator::kDifferentiator; break;
    default: spec.controller.estimator = core::Estimator::kMeasured; break;
  }
  const FaultKind kind = kSweepKinds[pick(4)];
  // Where: within 2 mm of the retracted or the extended soft limit (0.5 to
  // 2 mm inside it: 2.5 to 4 mm from the end stop; a setpoint on the soft
  // limit itself lets noise touch it, a stroke fault), or anywhere in
  // mid-stroke; the axis moves toward the near end.
  const int region = pick(3);
  double target_m = 0.0, dir = 1.0;
  if (region == 0) {
    target_m = kSoftMinM + 0.0005 + 0.0015 * draw.uniform();
    dir = -1.0;
  } else if (region == 1) {
    target_m = kSoftMaxM - 0.0005 - 0.0015 * draw.uniform();
  } else {
    target_m = 0.07 + 0.36 * draw.uniform();  // a 60 mm move from either side stays inside
    dir = draw.uniform() < 0.5 ? -1.0 : 1.0;
  }
  // How: at rest on the target, a short step (up to 1.5 mm, inside the
  // following window) or a profiled move of 20-60 mm.
  const int motion = pick(3);
  double t_s = 0.0;
  spec.setpoint.target_m = target_m;
  if (motion == 0) {
    spec.setpoint.kind = SetpointKind::kStep;
    spec.setpoint.start_m = target_m;
    t_s = 0.02 + 0.28 * draw.uniform();
  } else if (motion == 1) {
    spec.setpoint.kind = SetpointKind::kStep;
    spec.setpoint.start_m = target_m - dir * 0.0015 * draw.uniform();
    t_s = 0.005 + 0.095 * draw.uniform();
  } else {
    spec.setpoint.kind = SetpointKind::kMove;
    spec.setpoint.start_m = target_m - dir * (0.02 + 0.04 * draw.uniform());
    t_s = 0.02 + 0.38 * draw.uniform();
  }
  double param = default_param(kind);
  if (kind == FaultKind::kOffset) {
    // A reading offset by -d drives the piston +d: toward the near end.
    const double d = 0.0005 + 0.0015 * draw.uniform();
    param = -dir * d;
  }
  spec.faults = {FaultSpec{kind, t_s, param}};
  spec.ticks = spec.faults[0].tick() + kTailTicks;
  spec.supervisor = supervisor_config_for(spec.controller, spec.converters);
  return spec;
}

FaultSweepRun fault_sweep_run(std::uint64_t seed) {
  const RunSpec spec = fault_sweep_spec(seed);
  const Trace t = run_sil(spec);
  const FaultOutcome o = evaluate_fault_run(spec, t);
  FaultSweepRun r{};
  r.kind = o.kind;
  r.inject_tick = o.inject_tick;
  r.early = o.early_alarm;
  r.inside_stroke = o.inside_stroke;
  r.fault_code = o.fault_code;
  // A stroke fault taken after the true piston passed a soft limit is no
  // false alarm (the differentiator's overshoot at the end of a move into
  // a soft limit): the axis did leave the permitted range.
  bool beyond_soft = false;
  for (std::size_t k = 0; k < t.rows.size() && static_cast<std::int64_t>(k) < o.inject_tick; ++k) {
    if (t.rows[k].x[0] < kSoftMinM || t.rows[k].x[0] > kSoftMaxM) beyond_soft = true;
    if (t.rows[k].fault_taken != 0 && r.early_code == 0) r.early_code = t.rows[k].fault_taken;
  }
  if (r.early && r.early_code == static_cast<std::uint8_t>(supervisor::FaultCode::kStrokeLimit) && beyond_soft) {
    r.early = false;
    r.stroke_before = true;
  }
  for (const TraceRow& row : t.rows) {
    const double d = row.x[0] < kEndM - row.x[0] ? row.x[0] : kEndM - row.x[0];
    if (d < r.closest_to_end_m) r.closest_to_end_m = d;
  }
  // Observable: offsets and valve-stuck as the campaign has them; stuck
  // and jam by the travel commanded (and, stuck, travelled) since.
  r.observable_tick = o.observable_tick;
  if (o.kind == FaultKind::kStuck || o.kind == FaultKind::kLoadJam) {
    const double kqa = core::kNominalPlant.kqa_mps_per_v;
    double asked_m = 0.0;
    std::int64_t k = o.inject_tick;
    const double x0 = t.rows.at(static_cast<std::size_t>(k)).x[0];
    for (; k < static_cast<std::int64_t>(t.rows.size()); ++k) {
      const TraceRow& row = t.rows[static_cast<std::size_t>(k)];
      asked_m += kqa * row.u_v * core::kControlPeriodS;
      // A jam: asked for within the last kJamWindowTicks (a command that
      // keeps asking for 10 mm/s, 1 V, not one creeping for seconds).
      if (o.kind == FaultKind::kLoadJam && k - kJamWindowTicks >= o.inject_tick)
        asked_m -= kqa * t.rows[static_cast<std::size_t>(k - kJamWindowTicks)].u_v * core::kControlPeriodS;
      if ((asked_m < 0 ? -asked_m : asked_m) >= kCommandedTravelM) break;
      const double moved = row.x[0] - x0;
      if (o.kind == FaultKind::kStuck && (moved < 0 ? -moved : moved) >= kCommandedTravelM) break;
    }
    r.observable_tick = k;
  }
  r.observable = r.observable_tick < static_cast<std::int64_t>(t.rows.size());
  for (std::size_t k = static_cast<std::size_t>(o.inject_tick); k < t.rows.size() && r.detect_tick < 0; ++k)
    if (t.rows[k].fault_taken != 0) r.detect_tick = static_cast<std::int64_t>(k);
  // Counted from the observable tick; a detection before it is in time.
  r.latency_ticks = r.detect_tick < 0 ? -1 : (r.detect_tick > r.observable_tick ? r.detect_tick - r.observable_tick : 0);
  return r;
}

FaultSweepSummary run_fault_sweep(std::uint64_t first, std::uint64_t n,
                                  const std::function<void(std::uint64_t)>& progress) {
  FaultSweepSummary s{};
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t seed = first + i;
    const FaultSweepRun r = fault_sweep_run(seed);
    if (r.closest_to_end_m < s.closest_to_end_m) s.closest_to_end_m = r.closest_to_end_m;
    bool bad = r.early || !r.inside_stroke;
    if (r.early) ++s.early;
    if (!r.inside_stroke) ++s.outside;
    if (r.stroke_before) {
      ++s.stroke_before;
    } else if (r.detect_tick < 0) {
      if (r.observable) {
        ++s.missed;
        bad = true;
      } else {
        ++s.unobservable;
      }
    } else {
      const auto k = static_cast<std::size_t>(r.kind);
      if (r.latency_ticks > s.worst_latency[k]) s.worst_latency[k] = r.latency_ticks;
      if (r.latency_ticks > sweep_latency_bound(r.kind)) {
        ++s.late;
        bad = true;
      }
    }
    if (bad && s.first_bad_seed == 0) s.first_bad_seed = seed;
    ++s.runs;
    if (progress) progress(i);
  }
  return s;
}

}  // namespace aquaservo::plant_sim
