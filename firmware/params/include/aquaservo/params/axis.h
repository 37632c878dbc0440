// From a checked parameter set to what the loop shell takes: the
// controller configuration, the step gains and the axis (setpoint range,
// valve sign, sensor scaling). Shared by the host simulator and the
// target's DISABLED-only apply path, so both run one code path.
#pragma once

#include "aquaservo/core/config.h"
#include "aquaservo/core/controller.h"
#include "aquaservo/loop/control_loop.h"
#include "aquaservo/params/design_check.h"

namespace aquaservo::params {

/// A parameter set made ready for loop::ControlLoop::configure().
struct Applied {
  DesignCheck check;                ///< the design and its verdict
  core::ControllerConfig config{};  ///< estimator, design, Kp, p_f, setpoint, observer start
  core::StepGains<float> gains{};   ///< valid when check.ok()
  loop::Axis axis{};                ///< stroke, soft limits, valve sign, sensor scaling
};

/// Designs and checks p into a (in place: the target keeps it static);
/// run-time fields of `run` (setpoint, observer start) are kept, the design
/// fields come from p. Configure time only: milliseconds on a Cortex-M4F.
constexpr void apply(const ParamSet& p, const core::ControllerConfig& run, Applied& a) {
  check_design(p, a.check);
  a.config = run;
  a.config.estimator = a.check.config.estimator;
  a.config.design = a.check.config.design;
  a.config.kp_v_per_m = a.check.config.kp_v_per_m;
  a.config.pf_rad_s = a.check.config.pf_rad_s;
  a.config.observer_gain = a.check.config.observer_gain;
  a.config.design_noise_std_m = a.check.config.design_noise_std_m;
  a.config.design_resolution_m = a.check.config.design_resolution_m;
  a.config.disturbance_v_rt_hz = a.check.config.disturbance_v_rt_hz;
  if (!a.check.ok()) return;
  a.gains = step_gains<float>(a.check, p);
  a.axis.stroke_min_m = static_cast<float>(p.stroke_min_m);
  a.axis.stroke_max_m = static_cast<float>(p.stroke_max_m);
  a.axis.setpoint_min_m = static_cast<float>(p.soft_min_m);
  a.axis.setpoint_max_m = static_cast<float>(p.soft_max_m);
  a.axis.valve_sign = static_cast<float>(p.valve_sign);
  // Extending the plant's gain is 2r/(1+r) Kqa, retracting 2/(1+r) Kqa
  // (Kqa their mean, as identified): scale each direction back to Kqa.
  const double r = p.valve_extend_retract_ratio;
  a.axis.valve_extend_scale = static_cast<float>((1.0 + r) / (2.0 * r));
  a.axis.valve_retract_scale = static_cast<float>((1.0 + r) / 2.0);
  a.axis.valve_null_offset_v = static_cast<float>(p.valve_null_offset_v);
  a.axis.valve_deadband_v = static_cast<float>(p.valve_deadband_v);
  // Integral action: wi Ts per tick, only within 0.5 mm of the setpoint
  // (a step's transient does not wind it up), trim bounded to 0.5 mm
  // (1.25 V at the default Kp: several times any holding command).
  a.axis.integral_per_tick = static_cast<float>(p.design_integral_rad_s * core::kControlPeriodS);
  a.axis.integral_band_m = p.design_integral_rad_s > 0.0 ? 5e-4f : 0.0f;
  a.axis.integral_limit_m = p.design_integral_rad_s > 0.0 ? 5e-4f : 0.0f;
  a.axis.sensor_scale_given = sensor_kind(p) != SensorKind::kBoard;
  a.axis.sensor_m_per_count = static_cast<float>(p.sensor_m_per_count);
  a.axis.sensor_offset_m = static_cast<float>(p.sensor_offset_m);
}

/// apply() returning its result (host).
constexpr Applied apply(const ParamSet& p, const core::ControllerConfig& run = {}) {
  Applied a{};
  apply(p, run, a);
  return a;
}

}  // namespace aquaservo::params
