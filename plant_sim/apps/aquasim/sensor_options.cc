#include "sensor_options.h"

#include "aquaservo/core/kalman.h"

namespace aquaservo::aquasim {

using cli::Flag;

namespace {

constexpr int kOversampling[3] = {1, 4, 16};

// Records that name was given, for the cross-flag checks.
Flag noted(Flag f, std::vector<std::string>& list) {
  const std::string name = f.name;
  return std::move(f).also([&list, name] { list.push_back(name); });
}

}  // namespace

Flag converter_bits(std::string name, int& target, std::string help) {
  Flag f = cli::integer(std::move(name), "BITS", "bits", target, 0, 24, std::move(help));
  f.accepts = "0 (ideal) or [8, 24]";
  f.apply = [inner = f.apply](const Flag& self, const std::string& v) {
    const std::optional<std::int64_t> n = cli::decimal_int(v);
    if (n && *n > 0 && *n < 8) cli::refuse(self, v);
    inner(self, v);
  };
  return f;
}

const char* sensor_name(plant_sim::PositionSensor s) {
  switch (s) {
    case plant_sim::PositionSensor::kAnalog: return "analog";
    case plant_sim::PositionSensor::kSsi: return "ssi";
    case plant_sim::PositionSensor::kIdeal: break;
  }
  return "ideal";
}

const char* observer_gain_name(core::ObserverGain g) {
  return g == core::ObserverGain::kKalman ? "kalman" : "poles";
}

std::vector<Flag> sensor_flags(plant_sim::ConverterOptions& conv, core::ControllerConfig& c,
                               SensorChoice& s) {
  using L = core::ConfigLimits;
  s.conv = &conv;
  s.cfg = &c;
  return {
      cli::number("--noise-std", "M", "m", conv.noise_std_m, 0.0, 0.01,
                  "position sensor noise, standard deviation (0 = off)"),
      converter_bits("--adc-bits", conv.adc_bits, "ideal sensor: position ADC resolution over the stroke")
          .also([&s] { s.adc_bits_given = true; }),
      cli::choice("--sensor", conv.sensor, {"ideal", "analog", "ssi"},
                  "position transducer: ideal converter, 4-20 mA into the board's ADC, SSI"),
      noted(cli::choice_flag("--oversampling", {"1", "4", "16"}, s.oversampling_index,
                             "analog: ADC conversions averaged per 1 ms tick",
                             [&s](int i) { s.oversampling_index = i; }),
            s.analog_flags),
      noted(cli::number("--adc-noise-lsb", "LSB", "LSB rms", conv.adc_noise_lsb, 0.0, 8.0,
                        "analog: converter noise per conversion"),
            s.analog_flags),
      noted(cli::integer("--ssi-bits", "N", "bits", conv.ssi_frame_bits, 24, 26,
                         "ssi: frame length, position bits plus the error bit"),
            s.ssi_flags),
      noted(cli::choice_flag("--ssi-code", {"gray", "binary"}, conv.ssi_gray ? 0 : 1,
                             "ssi: position code of the frame",
                             [&conv](int i) { conv.ssi_gray = i == 0; }),
            s.ssi_flags),
      noted(cli::number("--ssi-resolution", "M", "m", conv.ssi_resolution_m, 1e-6, 5e-6,
                        "ssi: transducer resolution, metres per count"),
            s.ssi_flags),
      noted(cli::number("--ssi-latency", "US", "us", conv.ssi_latency_us, 0.0, 1000.0,
                        "ssi: transducer's sampling latency before the frame is read"),
            s.ssi_flags),
      cli::choice("--observer", c.observer_gain, {"poles", "kalman"},
                  "observer gain: the paper's poles, or Kalman for the run's sensor")
          .also([&s] { s.observer_given = true; }),
      noted(cli::number("--design-noise-std", "M", "m", s.design_noise_std_m, 0.0,
                        L::kMaxDesignNoiseM,
                        "kalman: sensor noise std the gain is designed for")
                .also([&s] { s.design_noise_given = true; })
                .defaults_to("the run's --noise-std (and converter noise)"),
            s.kalman_flags),
      noted(cli::number("--disturbance", "V_RT_HZ", "V/sqrt(Hz)", c.disturbance_v_rt_hz,
                        L::kMinDisturbanceVRtHz, L::kMaxDisturbanceVRtHz,
                        "kalman: process noise, an equivalent valve-input disturbance density"),
            s.kalman_flags),
  };
}

void finish_sensor_options(SensorChoice& s) {
  plant_sim::ConverterOptions& conv = *s.conv;
  core::ControllerConfig& c = *s.cfg;
  const bool analog = conv.sensor == plant_sim::PositionSensor::kAnalog;
  const bool ssi = conv.sensor == plant_sim::PositionSensor::kSsi;
  if (!analog && !s.analog_flags.empty())
    throw cli::UsageError(s.analog_flags.front() + ": applies to --sensor analog only");
  if (!ssi && !s.ssi_flags.empty())
    throw cli::UsageError(s.ssi_flags.front() + ": applies to --sensor ssi only");
  if (s.adc_bits_given && (analog || ssi))
    throw cli::UsageError(std::string("--adc-bits: applies to --sensor ideal only (--sensor ") +
                          sensor_name(conv.sensor) + " has its own converter)");
  if (s.observer_given && c.estimator != core::Estimator::kObserver)
    throw cli::UsageError("--observer: applies to --estimator observer only");
  const bool kalman = c.observer_gain == core::ObserverGain::kKalman;
  if (!kalman && !s.kalman_flags.empty())
    throw cli::UsageError(s.kalman_flags.front() + ": applies to --observer kalman only");
  conv.oversampling = kOversampling[s.oversampling_index];
  if (!kalman) return;
  c.design_noise_std_m = static_cast<float>(
      s.design_noise_given ? s.design_noise_std_m : plant_sim::design_noise_std_m(conv));
  c.design_resolution_m = static_cast<float>(plant_sim::design_resolution_m(conv));
  if (core::validate(c) != core::ConfigError::kOk)
    throw cli::UsageError("--design-noise-std: the Kalman design needs sqrt(sigma^2 + q^2/12) >= 1e-09 m");
}

}  // namespace aquaservo::aquasim
