// Default monitor configuration. Each number's reason is in
// docs/supervisor.md ("Monitors"); tests/sil pin that the defaults raise no
// false alarm over the fault-free sweep and catch every injected fault.
#pragma once

#include "aquaservo/supervisor/monitor_config.h"

namespace aquaservo::supervisor {

/// Model-error floor of the innovation scale, metres: the innovation a
/// fault-free plant inside the accepted uncertainty (Kqa +-20 %, wn +-20 %,
/// delta +-50 %) produces without any noise (docs/supervisor.md).
inline constexpr double kInnovationModelFloorM = 15.0e-6;

/// The same floor for the Kalman observer, metres. Its gain is far lower
/// than the pole-placement observer's, so model error leaves a larger
/// innovation: at most 678 um over seeds 1-3000 of the fault-free sweep
/// with the filter designed for each run's noise (1-10 um, default
/// disturbance). The CUSUM grows only beyond |nu| = 2 sigma >= 700 um.
inline constexpr double kKalmanInnovationModelFloorM = 350.0e-6;

/// The configuration a device starts with.
constexpr SupervisorConfig default_config() {
  SupervisorConfig c{};
  auto set = [&c](Monitor m, float threshold, std::uint16_t debounce, Reaction r) {
    c.monitors[static_cast<std::size_t>(m)] = MonitorConfig{true, threshold, debounce, r};
  };
  set(Monitor::kPositionInput, 0.0f, 1, Reaction::kDisable);
  set(Monitor::kFrozenSensor, 0.002f, 3, Reaction::kDisable);
  set(Monitor::kInnovation, 50.0f, 1, Reaction::kDisable);
  set(Monitor::kFollowingError, 0.0015f, 10, Reaction::kDisable);
  set(Monitor::kStrokeLimit, 0.0f, 1, Reaction::kDisable);
  set(Monitor::kValveOutput, 0.0f, 1, Reaction::kDisable);
  set(Monitor::kOverrun, 1.0f, 1, Reaction::kHold);
  set(Monitor::kMissedTicks, 3.0f, 1, Reaction::kDisable);
  set(Monitor::kLinkTimeout, 0.0f, 50, Reaction::kHold);
  set(Monitor::kValveDirection, 1.0e-4f, 1, Reaction::kDisable);
  c.stroke_min_m = 0.0f;  // the compiled-in axis; a parameter set's comes with loop::apply_stroke()
  c.stroke_max_m = 0.5f;
  c.soft_min_m = 0.002f;
  c.soft_max_m = 0.498f;
  c.following_speed_mps = 0.05f;
  c.innovation_sigma_m = 2.0e-5f;
  c.innovation_drift = 4.0f;
  c.sensor_noise_m = 0.0f;
  return c;
}

static_assert(validate(default_config()).error == SupervisorConfigError::kOk);

}  // namespace aquaservo::supervisor
