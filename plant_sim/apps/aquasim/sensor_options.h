// The position-sensor and estimator-design flags `aquasim run` and
// `aquasim design` share: which transducer, its converter and noise, and
// how the observer's gain is chosen for it.
#pragma once

#include <string>
#include <vector>

#include "aquaservo/cli/cli.h"
#include "aquaservo/core/config.h"
#include "aquaservo/plant_sim/sensors.h"

namespace aquaservo::aquasim {

/// What the shared flags filled in, beyond the options they are bound to.
struct SensorChoice {
  plant_sim::ConverterOptions* conv = nullptr;  ///< the run's converters (bound by sensor_flags)
  core::ControllerConfig* cfg = nullptr;        ///< the run's controller (bound by sensor_flags)
  int oversampling_index = 2;     ///< --oversampling: index into 1, 4, 16
  double design_noise_std_m = 0.0;  ///< --design-noise-std value
  bool design_noise_given = false;
  std::vector<std::string> analog_flags;  ///< analog-only flags given
  std::vector<std::string> ssi_flags;     ///< ssi-only flags given
  std::vector<std::string> kalman_flags;  ///< kalman-only flags given
  bool adc_bits_given = false;
  bool observer_given = false;
};

/// A converter resolution flag: 0 = ideal, else 8..24 bits.
cli::Flag converter_bits(std::string name, int& target, std::string help);

/// The shared flags, bound to conv and cfg through s (which must outlive them).
std::vector<cli::Flag> sensor_flags(plant_sim::ConverterOptions& conv, core::ControllerConfig& cfg,
                                    SensorChoice& s);

/// After parsing: refuses flags that do not apply to the chosen sensor or
/// observer (UsageError naming the flag), stores the derived options, and
/// for --observer kalman fills the controller's design noise from the
/// run's sensor (or --design-noise-std) and validates it.
void finish_sensor_options(SensorChoice& s);

/// Human names ("ideal", "analog", "ssi"; "poles", "kalman").
const char* sensor_name(plant_sim::PositionSensor s);
const char* observer_gain_name(core::ObserverGain g);

}  // namespace aquaservo::aquasim
