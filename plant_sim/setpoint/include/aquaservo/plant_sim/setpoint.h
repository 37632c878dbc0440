// Setpoint sources of a simulated run: the paper's plain steps, a general
// profiled move (or a sequence of them), a sine, and a recorded trajectory.
//
// Profiled moves run on the firmware's own generator (the loop's
// move_to()); a sine or a trajectory is streamed from the host one
// reference state per tick (the loop's set_reference()), with the model
// feedforward of its rates.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquaservo/core/feedforward.h"
#include "aquaservo/motion/limits.h"

namespace aquaservo::plant_sim {

/// What drives the reference.
enum class SetpointKind : std::uint8_t {
  kScenario,    ///< the paper's step of RunSpec::scenario (default)
  kStep,        ///< plain step start_m -> target_m, the paper's law
  kMove,        ///< profiled move start_m -> target_m with feedforward, then `moves`
  kSine,        ///< start_m + amplitude sin(2 pi f t), with feedforward
  kTrajectory,  ///< recorded (t, r) rows, linear between rows, with feedforward
};

/// One further move of a sequence: at tick at_tick, a new target.
struct TimedMove {
  std::int64_t at_tick;
  float target_m;
};

/// One row of a recorded trajectory.
struct TrajectoryPoint {
  double t_s;
  double r_m;
};

/// Everything that defines the reference of one run.
struct SetpointSpec {
  SetpointKind kind = SetpointKind::kScenario;
  double start_m = 0.25;   ///< plant at rest here at t = 0 (not kScenario)
  double target_m = 0.28;  ///< kStep, kMove
  motion::Limits limits = motion::default_limits();  ///< kMove
  std::vector<TimedMove> moves;         ///< kMove: later targets, ascending ticks
  double sine_amplitude_m = 0.01;       ///< kSine
  double sine_freq_hz = 1.0;            ///< kSine
  std::vector<TrajectoryPoint> trajectory;  ///< kTrajectory: ascending t, t[0] >= 0
};

/// Reference state of a streamed source (kSine, kTrajectory) at t_s, in
/// the step's float: a sine with its exact derivatives; a trajectory
/// linear between rows (slope as velocity, no acceleration or jerk), held
/// at its first row before and its last row after.
core::Reference<float> streamed_reference(const SetpointSpec& s, double t_s);

/// Reads a trajectory file: rows "t_s,r_m", or a header line naming the
/// columns (t or t_s, r or r_m, others ignored: a run's CSV) and rows of
/// as many values. Valid when every value is finite, t strictly increasing from
/// t >= 0, and r inside [lo_m, hi_m]. On error returns false with err one
/// line naming the file's line; points untouched.
bool load_trajectory(const std::string& path, double lo_m, double hi_m,
                     std::vector<TrajectoryPoint>& points, std::string& err);

}  // namespace aquaservo::plant_sim
