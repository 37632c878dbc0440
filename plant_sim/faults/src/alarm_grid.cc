#include "aquaservo/plant_sim/alarm_grid.h"

#include <cmath>

#include "aquaservo/plant_sim/noise.h"

namespace aquaservo::plant_sim {

RunSpec alarm_grid_spec(std::uint64_t seed) {
  GaussianNoise draw(seed * 104729u + 3u);
  const auto pick = [&draw](int n) { return draw_index(draw, n); };
  RunSpec spec{};
  spec.supervised = true;
  spec.converters.seed = seed;
  spec.scales.wn = 0.8 + 0.4 * draw.uniform();
  spec.scales.kqa = 0.8 + 0.4 * draw.uniform();
  spec.scales.delta = 0.5 + 1.0 * draw.uniform();
  // Sensor: ideal, a 12-16 bit converter, the analog front end, SSI.
  ConverterOptions& c = spec.converters;
  switch (pick(4)) {
    case 0: break;
    case 1: c.adc_bits = 12 + pick(5); break;
    case 2:
      c.sensor = PositionSensor::kAnalog;
      c.adc_noise_lsb = draw.uniform();  // above ~1.1 LSB per conversion: refused (declared noise > 50 um)
      break;
    default:
      c.sensor = PositionSensor::kSsi;
      c.ssi_resolution_m = 1e-6 + 4e-6 * draw.uniform();
      break;
  }
  c.noise_std_m = 10.0e-6 * draw.uniform();
  // Estimator and observer gain; Kp log-uniform over 300..6000 V/m.
  core::ControllerConfig& k = spec.controller;
  switch (pick(4)) {
    case 0: break;
    case 1:
      k.observer_gain = core::ObserverGain::kKalman;
      k.design_noise_std_m = static_cast<float>(design_noise_std_m(c) > 1e-6 ? design_noise_std_m(c) : 1e-6);
      k.design_resolution_m = static_cast<float>(design_resolution_m(c));
      break;
    case 2: k.estimator = core::Estimator::kDifferentiator; break;
    default: k.estimator = core::Estimator::kMeasured; break;
  }
  k.kp_v_per_m = static_cast<float>(300.0 * std::exp(std::log(20.0) * draw.uniform()));
  // Setpoint source.
  SetpointSpec& s = spec.setpoint;
  s.start_m = 0.1 + 0.3 * draw.uniform();
  spec.ticks = 600;
  switch (pick(4)) {
    case 0:  // a step of up to +-30 mm
      s.kind = SetpointKind::kStep;
      s.target_m = s.start_m + 0.06 * (draw.uniform() - 0.5);
      break;
    case 1:  // a profiled move of up to +-100 mm, re-targeted half-way
      s.kind = SetpointKind::kMove;
      s.target_m = s.start_m + 0.2 * (draw.uniform() - 0.5);
      s.moves = {{300 + pick(300), static_cast<float>(s.start_m + 0.05 * (draw.uniform() - 0.5))}};
      spec.ticks = 1500;
      break;
    case 2:  // a sine of 1-5 mm at 0.5-2 Hz (at most 63 mm/s)
      s.kind = SetpointKind::kSine;
      s.sine_amplitude_m = 0.001 + 0.004 * draw.uniform();
      s.sine_freq_hz = 0.5 + 1.5 * draw.uniform();
      spec.ticks = 1000;
      break;
    default: {  // a recorded trajectory: three ramps of up to +-10 mm at <= 50 mm/s
      s.kind = SetpointKind::kTrajectory;
      double r = s.start_m, t = 0.0;
      s.trajectory = {{0.0, r}};
      for (int i = 0; i < 3; ++i) {
        t += 0.2 + 0.2 * draw.uniform();
        r += 0.02 * (draw.uniform() - 0.5);
        s.trajectory.push_back({t, r});
      }
      spec.ticks = static_cast<std::int64_t>(t * 1000.0) + 200;
      break;
    }
  }
  spec.supervisor = supervisor_config_for(spec.controller, spec.converters);
  return spec;
}

FalseAlarmSummary run_alarm_grid(std::uint64_t first, std::uint64_t n,
                                 const std::function<void(std::uint64_t)>& progress) {
  return run_false_alarm_sweep(first, n, progress, alarm_grid_spec);
}

}  // namespace aquaservo::plant_sim
