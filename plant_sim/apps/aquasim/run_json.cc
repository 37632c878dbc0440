#include "run_json.h"

#include <cmath>
#include <cstdio>

namespace aquaservo::aquasim {

namespace {

std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::string str(const char* s) { return std::string("\"") + s + "\""; }

}  // namespace

std::string summary_json(const RunOptions& o, const plant_sim::Summary& s) {
  const auto& c = o.spec.controller;
  const auto& v = o.spec.converters;
  const bool kalman = c.estimator == core::Estimator::kObserver &&
                      c.observer_gain == core::ObserverGain::kKalman;
  std::string j = "{";
  auto key = [&j](const char* k, const std::string& value) {
    if (j.size() > 1) j += ", ";
    j += str(k) + ": " + value;
  };
  key("scenario", str(o.spec.scenario == plant_sim::Scenario::kShort ? "short" : "long"));
  key("estimator", str(estimator_name(c.estimator)));
  key("observer", str(observer_gain_name(c.observer_gain)));
  key("sensor", str(sensor_name(v.sensor)));
  key("noise_std_m", num(v.noise_std_m));
  key("seed", std::to_string(v.seed));
  key("design_noise_std_m", kalman ? num(static_cast<double>(c.design_noise_std_m)) : "null");
  key("design_resolution_m", kalman ? num(static_cast<double>(c.design_resolution_m)) : "null");
  key("disturbance_v_rt_hz", kalman ? num(static_cast<double>(c.disturbance_v_rt_hz)) : "null");
  key("duration_s", num(static_cast<double>(o.spec.ticks) * core::kControlPeriodS));
  key("settled", s.settled ? "true" : "false");
  key("settling_time_s", num(s.settling_time_s));
  key("overshoot_pct", num(s.overshoot_pct));
  key("saturation_time_s", num(s.saturation_time_s));
  key("final_error_m", num(s.final_error_m));
  key("max_position_est_error_m", num(s.max_position_est_error_m));
  key("max_velocity_est_error_mps", num(s.max_velocity_est_error_mps));
  key("iae_velocity_est_m", num(s.iae_velocity_est_m));
  key("activity_from_s", num(s.activity_from_s));
  key("u_std_v", num(s.u_std_v));
  key("u_peak_to_peak_v", num(s.u_peak_to_peak_v));
  key("valve_travel_v_per_s", num(s.valve_travel_v_per_s));
  key("position_jitter_m", num(s.position_jitter_m));
  return j + "}\n";
}

}  // namespace aquaservo::aquasim
