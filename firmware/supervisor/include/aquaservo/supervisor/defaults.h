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

/// Frozen sensor: model travel with an unchanged code that trips, metres
/// (plus 1.5 LSB). The model leads a real piston by at most its lag
/// uncertainty times the speed (0.1 mm at full speed) and a real piston
/// covers at least 75 % of the model's travel, so 0.4 mm is a moved code
/// for any resolution up to 0.15 mm; at 75 mm/s it is 5 ms of travel.
inline constexpr float kFrozenTravelM = 4.0e-4f;

/// Residual test: the noise floor in standard deviations of the sensor
/// noise (6 sigma: 2e-9 per tick for Gaussian noise).
inline constexpr float kResidualSigmas = 6.0f;

/// Sensor noise std dev assumed when none is declared, metres: the upper end
/// of the fault-free sweep's 0..10 um (a magnetostrictive transducer's
/// jitter). A master or the host declares more (aquasim run: --noise-std).
inline constexpr float kDeclaredNoiseM = 10.0e-6f;

/// The configuration a device starts with.
constexpr SupervisorConfig default_config() {
  SupervisorConfig c{};
  auto set = [&c](Monitor m, float threshold, std::uint16_t debounce, Reaction r) {
    c.monitors[static_cast<std::size_t>(m)] = MonitorConfig{true, threshold, debounce, r};
  };
  set(Monitor::kPositionInput, 0.0f, 1, Reaction::kDisable);
  set(Monitor::kFrozenSensor, kFrozenTravelM, 1, Reaction::kDisable);
  set(Monitor::kInnovation, kResidualSigmas, 1, Reaction::kDisable);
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
  c.sensor_noise_m = kDeclaredNoiseM;
  return c;
}

static_assert(validate(default_config()).error == SupervisorConfigError::kOk);

}  // namespace aquaservo::supervisor
