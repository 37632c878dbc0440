// On-target cost of one control step, in timestamp units.
//
// The batch runs the real Controller<T>::step (T: the image's step scalar,
// float or fixed point, step_scalar.h) through a call the
// compiler may not inline or drop, on a position sequence that keeps the
// observer and differentiator busy; a second batch around an empty step of
// the same shape is the baseline, so loop and call overhead cancel. Under
// QEMU -icount shift=0 one timestamp count of the 25 MHz timer is exactly
// 40 instructions (62.5 for the microbit's 16 MHz timer).
#pragma once

#include <cstdint>
#include <type_traits>

#include "aquaservo/app/step_scalar.h"
#include "aquaservo/core/controller.h"
#include "aquaservo/motion/generator.h"
#include "aquaservo/protocol/messages.h"

namespace aquaservo::app {

/// One step, kept out of line so its cost is what the batch measures.
/// noipa: no inlining and no interprocedural cloning, so this and
/// bench_empty() are called exactly alike.
template <class T>
[[gnu::noipa]] core::Command<T> bench_step(core::Controller<T>& c, const core::Measurement<T>& m) {
  return c.step(m);
}

/// One profiled step as the loop runs it during a move: the generator's
/// next reference, then the step following it with feedforward.
template <class T>
[[gnu::noipa]] core::Command<T> bench_motion_step(motion::GeneratorT<T>& g, core::Controller<T>& c,
                                                  const core::Measurement<T>& m) {
  return c.step(m, g.step(m.position_m));
}

/// The baseline of the profiled bench: the same call shape, no work.
template <class T>
[[gnu::noipa]] core::Command<T> bench_motion_empty(motion::GeneratorT<T>&, core::Controller<T>&,
                                                   const core::Measurement<T>& m) {
  return {m.position_m, {}};
}

/// The baseline: the same call, arguments and result registers, no work
/// beyond loading the position and zeroing the estimate.
template <class T>
[[gnu::noipa]] core::Command<T> bench_empty(core::Controller<T>&, const core::Measurement<T>& m) {
  return {m.position_m, {}};
}

/// The i-th position of the bench's sequence, 0.275 m + 1 um x (i mod
/// 1024), in T (both batches compute it alike, so its cost cancels).
template <class T>
T bench_position(std::uint32_t i) {
  if constexpr (std::is_same_v<T, float>) {
    return 0.275f + 1e-6f * static_cast<float>(i & 1023u);
  } else {
    static constexpr T kStart = core::scalar_from<T>(0.275), kStep = core::scalar_from<T>(1e-6);
    return kStart + kStep * T(static_cast<int>(i & 1023u));
  }
}

/// What the batch keeps of each step's command so that it is not dropped.
template <class T>
auto bench_sink(T v) {
  if constexpr (std::is_same_v<T, float>) return v;
  else return v.raw();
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
template <class T, class Clock, class Step, class Empty, class... Args>
protocol::BenchReply time_batches(const protocol::Bench& req, Clock& clock, Step step,
                                  Empty empty, Args&... args) {
  volatile decltype(bench_sink(T{})) sink{};
  core::Measurement<T> m{bench_position<T>(0), T{}, T{}};
  const std::uint32_t t0 = clock.timestamp();
  for (std::uint32_t i = 0; i < req.iterations; ++i) {
    m.position_m = bench_position<T>(i);
    sink = bench_sink(step(args..., m).valve_v);
    if (i % kBenchStepsPerWatchdogService == 0) clock.service_watchdog();
  }
  const std::uint32_t t1 = clock.timestamp();
  for (std::uint32_t i = 0; i < req.iterations; ++i) {
    m.position_m = bench_position<T>(i);
    sink = bench_sink(empty(args..., m).valve_v);
    if (i % kBenchStepsPerWatchdogService == 0) clock.service_watchdog();
  }
  const std::uint32_t t2 = clock.timestamp();
  (void)sink;
  return {req.estimator, req.iterations, t1 - t0, t2 - t1, clock.timestamp_hz()};
}

/// Runs both batches of the paper's step and returns the reply. req must
/// carry a validated estimator and 1..kMaxBenchIterations.
template <class T = float, class Clock>
protocol::BenchReply run_bench(const protocol::Bench& req, Clock& clock) {
  core::ControllerConfig cfg{};
  cfg.estimator = req.estimator;
  core::Controller<T> ctrl(cfg);
  return time_batches<T>(req, clock, bench_step<T>, bench_empty<T>, ctrl);
}

/// The profiled batches on controller ctrl: the generator lives in this
/// frame, so it is never on the stack beside the design's deep path (the
/// controller's gains, computed by the caller first): on the 16 KiB
/// Cortex-M0 the two together would exceed its main stack.
template <class T, class Clock>
[[gnu::noinline]] protocol::BenchReply time_motion_batches(const protocol::Bench& req, Clock& clock,
                                                           core::Controller<T>& ctrl) {
  motion::GeneratorT<T> gen(0.0f);
  const motion::Limits slow{motion::LimitRanges::kMinVelocityMps, 9.0f, 1620.0f};
  gen.move_to(0.5f, slow);
  return time_batches<T>(req, clock, bench_motion_step<T>, bench_motion_empty<T>, gen, ctrl);
}

/// The same for the profiled step: a move slow enough (1 mm/s over the
/// stroke, 500 s) that every timed step evaluates a segment, as mid-move.
template <class T = float, class Clock>
protocol::BenchReply run_bench_motion(const protocol::Bench& req, Clock& clock) {
  core::ControllerConfig cfg{};
  cfg.estimator = req.estimator;
  core::Controller<T> ctrl(cfg);
  if constexpr (std::is_same_v<T, float>) {
    // Inline, as it always was on the M4F (its 4 KiB stack holds both; an
    // out-of-line call here moves GCC's inlining of the plain bench by an
    // instruction, docs/target.md's figures).
    motion::GeneratorT<T> gen(0.0f);
    const motion::Limits slow{motion::LimitRanges::kMinVelocityMps, 9.0f, 1620.0f};
    gen.move_to(0.5f, slow);
    return time_batches<T>(req, clock, bench_motion_step<T>, bench_motion_empty<T>, gen, ctrl);
  } else {
    return time_motion_batches<T>(req, clock, ctrl);
  }
}

}  // namespace aquaservo::app
