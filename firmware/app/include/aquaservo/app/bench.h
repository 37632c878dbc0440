// On-target cost of one control step, in timestamp units.
//
// The batch runs the real Controller<float>::step through a call the
// compiler may not inline or drop, on a position sequence that keeps the
// observer and differentiator busy; a second batch around an empty step of
// the same shape is the baseline, so loop and call overhead cancel. Under
// QEMU -icount shift=0 one timestamp count of the 25 MHz timer is exactly
// 40 instructions.
#pragma once

#include <cstdint>

#include "aquaservo/core/controller.h"
#include "aquaservo/motion/generator.h"
#include "aquaservo/protocol/messages.h"

namespace aquaservo::app {

/// One step, kept out of line so its cost is what the batch measures.
/// noipa: no inlining and no interprocedural cloning, so this and
/// bench_empty() are called exactly alike.
[[gnu::noipa]] inline core::Command<float> bench_step(core::Controller<float>& c,
                                                      const core::Measurement<float>& m) {
  return c.step(m);
}

/// One profiled step as the loop runs it during a move: the generator's
/// next reference, then the step following it with feedforward.
[[gnu::noipa]] inline core::Command<float> bench_motion_step(motion::Generator& g,
                                                             core::Controller<float>& c,
                                                             const core::Measurement<float>& m) {
  return c.step(m, g.step(m.position_m));
}

/// The baseline of the profiled bench: the same call shape, no work.
[[gnu::noipa]] inline core::Command<float> bench_motion_empty(motion::Generator&,
                                                              core::Controller<float>&,
                                                              const core::Measurement<float>& m) {
  return {m.position_m, {}};
}

/// The baseline: the same call, arguments and result registers, no work
/// beyond loading the position and zeroing the estimate.
[[gnu::noipa]] inline core::Command<float> bench_empty(core::Controller<float>&,
                                                       const core::Measurement<float>& m) {
  return {m.position_m, {}};
}

/// Batch steps between two service_watchdog() calls: 64 steps of at most
/// a few hundred cycles are well under a millisecond even on a 16 MHz core,
/// against the IWDG's 3.4 ms shortest timeout. Both batches call it alike,
/// so its cost cancels in the difference.
inline constexpr std::uint32_t kBenchStepsPerWatchdogService = 64;

/// Times `iterations` calls of step(args..., m) and of empty(args..., m)
/// with board.timestamp(), servicing the board's watchdog every
/// kBenchStepsPerWatchdogService steps (a started watchdog cannot be
/// stopped, and the bench masks the ticks that would refresh it); returns
/// the reply for req.
template <class Clock, class Step, class Empty, class... Args>
protocol::BenchReply time_batches(const protocol::Bench& req, Clock& clock, Step step,
                                  Empty empty, Args&... args) {
  volatile float sink = 0.0f;
  core::Measurement<float> m{0.275f, 0.0f, 0.0f};
  const std::uint32_t t0 = clock.timestamp();
  for (std::uint32_t i = 0; i < req.iterations; ++i) {
    m.position_m = 0.275f + 1e-6f * static_cast<float>(i & 1023u);
    sink = step(args..., m).valve_v;
    if (i % kBenchStepsPerWatchdogService == 0) clock.service_watchdog();
  }
  const std::uint32_t t1 = clock.timestamp();
  for (std::uint32_t i = 0; i < req.iterations; ++i) {
    m.position_m = 0.275f + 1e-6f * static_cast<float>(i & 1023u);
    sink = empty(args..., m).valve_v;
    if (i % kBenchStepsPerWatchdogService == 0) clock.service_watchdog();
  }
  const std::uint32_t t2 = clock.timestamp();
  (void)sink;
  return {req.estimator, req.iterations, t1 - t0, t2 - t1, clock.timestamp_hz()};
}

/// Runs both batches of the paper's step and returns the reply. req must
/// carry a validated estimator and 1..kMaxBenchIterations.
template <class Clock>
protocol::BenchReply run_bench(const protocol::Bench& req, Clock& clock) {
  core::ControllerConfig cfg{};
  cfg.estimator = req.estimator;
  core::Controller<float> ctrl(cfg);
  return time_batches(req, clock, bench_step, bench_empty, ctrl);
}

/// The same for the profiled step: a move slow enough (1 mm/s over the
/// stroke, 500 s) that every timed step evaluates a segment, as mid-move.
template <class Clock>
protocol::BenchReply run_bench_motion(const protocol::Bench& req, Clock& clock) {
  core::ControllerConfig cfg{};
  cfg.estimator = req.estimator;
  core::Controller<float> ctrl(cfg);
  motion::Generator gen(0.0f);
  const motion::Limits slow{motion::LimitRanges::kMinVelocityMps, 9.0f, 1620.0f};
  gen.move_to(0.5f, slow);
  return time_batches(req, clock, bench_motion_step, bench_motion_empty, gen, ctrl);
}

}  // namespace aquaservo::app
