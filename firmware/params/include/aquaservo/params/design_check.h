// From a parameter set to gains the loop may use, or a refusal with the
// reason. The same constexpr code runs in `aquasim design` and on the
// target (in DISABLED only: a few milliseconds of double arithmetic).
//
// A design is refused when it cannot work at the 1 kHz loop rate:
//   - the parameter set does not validate (validate.h);
//   - a requested pole lies beyond the Nyquist frequency pi/Ts, where it has
//     no distinct discrete image;
//   - the sampled model is not controllable or not observable (Ackermann's
//     matrices singular);
//   - the sampled closed loop with the estimator in use is not stable
//     (an eigenvalue on or outside the unit circle): the state loop
//     Phi - Gamma (K + Kp C), the observer error Phi - Ld C Phi, or the
//     5-state loop with the filtered differentiator.
//   - the default Kp (auto, design_defaults.h) falls outside the loop's
//     accepted 1..30000 V/m;
//   - the slowest closed-loop pole of that loop decays slower than
//     check.min_dominant_per_wn x the design's reach (|z| > e^(-f reach Ts);
//     reach = min(wn, 565.5 rad/s, 2 pi valve.bandwidth_hz),
//     design_defaults.h): a design made for another plant.
// The host adds the checks that need the valve's dynamics, the 1-tick
// delay and a frequency sweep (plant_sim loop_check.h): the loop with the
// valve stable, gain and phase margins, valve noise. Their codes live here
// too so that one list names every refusal.
// By the separation principle the observer-based loop's eigenvalues are
// those of the state loop and of the observer error (u uses the measured y
// in the Kp term, which does not break it: u = -(K + Kp C) x + K e).
#pragma once

#include <cstdint>

#include "aquaservo/core/config.h"
#include "aquaservo/core/controller.h"
#include "aquaservo/core/gains.h"
#include "aquaservo/core/kalman.h"
#include "aquaservo/core/roots.h"
#include "aquaservo/core/valve_model.h"
#include "aquaservo/core/design.h"
#include "aquaservo/params/design_defaults.h"
#include "aquaservo/params/validate.h"

namespace aquaservo::params {

/// Outcome of check_design(); values are stable (link status detail).
enum class DesignCode : std::uint8_t {
  kOk = 0,
  kInvalidSet = 1,          ///< validate() refused the set; see DesignCheck::param
  kPoleBeyondNyquist = 2,   ///< a feedback or observer pole has |s| >= pi/Ts
  kUncontrollable = 3,      ///< [Gamma, Phi Gamma, Phi^2 Gamma] is singular
  kUnobservable = 4,        ///< [C Phi; C Phi^2; C Phi^3] is singular
  kLoopUnstable = 5,        ///< eig(Phi - Gamma (K + Kp C)) on/outside the unit circle
  kObserverUnstable = 6,    ///< eig(Phi - Ld C Phi) on/outside the unit circle
  kDifferentiatorUnstable = 7,  ///< the 5-state differentiator loop is not stable
  kKalmanFailed = 8,        ///< the Riccati equation of the Kalman gain did not converge
  kKpOutOfRange = 9,        ///< the default Kp lies outside 1..30000 V/m
  kDominantTooSlow = 10,    ///< slowest closed-loop pole slower than check.min_dominant_per_wn x reach
  // Host-only (plant_sim loop_check.h): need the valve, the delay, a sweep.
  kValveLoopUnstable = 11,  ///< the loop with the valve dynamics and the 1-tick delay is not stable
  kGainMargin = 12,         ///< gain margin below check.min_gain_margin_db
  kPhaseMargin = 13,        ///< phase margin below check.min_phase_margin_deg
  kValveNoise = 14,         ///< rms valve noise above check.max_valve_noise_fraction of the range
};

/// One line for each code.
constexpr const char* describe(DesignCode c) {
  switch (c) {
    case DesignCode::kOk: return "design accepted";
    case DesignCode::kInvalidSet: return "the parameter set does not validate";
    case DesignCode::kPoleBeyondNyquist:
      return "a feedback or observer pole lies beyond the Nyquist frequency pi/Ts = 3141.6 rad/s";
    case DesignCode::kUncontrollable: return "the sampled plant model is not controllable";
    case DesignCode::kUnobservable:
      return "the sampled plant model is not observable from the position";
    case DesignCode::kLoopUnstable:
      return "the closed loop Phi - Gamma (K + Kp C) is not stable at 1 kHz (|z| >= 1)";
    case DesignCode::kObserverUnstable:
      return "the observer error Phi - Ld C Phi is not stable at 1 kHz (|z| >= 1)";
    case DesignCode::kDifferentiatorUnstable:
      return "the closed loop with the filtered differentiator is not stable at 1 kHz (|z| >= 1)";
    case DesignCode::kKalmanFailed:
      return "the Kalman gain's Riccati equation did not converge for these noise levels";
    case DesignCode::kKpOutOfRange:
      return "the default Kp for this plant lies outside 1..30000 V/m (give design.kp_v_per_m)";
    case DesignCode::kDominantTooSlow:
      return "the slowest closed-loop pole is slower than check.min_dominant_per_wn x the design's reach";
    case DesignCode::kValveLoopUnstable:
      return "the loop with the valve dynamics and the 1-tick delay is not stable";
    case DesignCode::kGainMargin: return "the gain margin is below check.min_gain_margin_db";
    case DesignCode::kPhaseMargin: return "the phase margin is below check.min_phase_margin_deg";
    case DesignCode::kValveNoise:
      return "the valve noise at sensor.noise_std_m exceeds check.max_valve_noise_fraction of the range";
  }
  return "unknown design error";
}

/// A stability verdict needs a margin: an eigenvalue within 1e-9 of the
/// unit circle counts as on it (a pole at s = 0 maps exactly to z = 1).
inline constexpr double kUnitCircleNorm2 = 1.0 - 2e-9;

/// Everything the check computed, accepted or not.
struct DesignCheck {
  DesignCode code = DesignCode::kOk;
  ParamError param{};              ///< the refusal of validate() for kInvalidSet
  ResolvedDesign resolved{};       ///< poles and Kp designed with (defaults resolved)
  double slowest_z_norm2 = 0.0;    ///< largest |z|^2 of the loop in use (ideal valve)
  core::PlantParams plant{};       ///< the plant of the set
  core::DesignTables tables{};     ///< every matrix of the design
  core::ControllerConfig config{}; ///< estimator, design, Kp, p_f for the loop
  core::RowVec<double, 3> k_used{};///< the feedback gain the loop applies (K or Kd)
  core::Roots<3> loop_s{};         ///< eig(A - B (K + Kp C)), continuous, rad/s
  core::Roots<3> observer_s{};     ///< eig(A - Ke C), continuous, rad/s
  core::Roots<3> loop_z{};         ///< eig(Phi - Gamma (K_used + Kp C))
  core::Roots<3> observer_z{};     ///< eig(Phi - Ld C Phi)
  core::Roots<5> differentiator_z{};  ///< the 5-state differentiator loop with Kp
  /// True when the loop may use the design.
  constexpr bool ok() const { return code == DesignCode::kOk; }
};

/// The sampled 5-state loop of the filtered differentiator, states
/// [x1 x2 x3 z_vel z_acc], closed by u = -Kp y - K [y, vel, acc] (r = 0),
/// exactly the recursion of core::FilteredDifferentiator.
constexpr core::Mat<double, 5, 5> differentiator_loop(const core::DesignTables& d,
                                                      const core::RowVec<double, 3>& k,
                                                      double kp_v_per_m, double pf_rad_s,
                                                      double ts_s) {
  const double b = 1.0 - core::filter_pole(pf_rad_s, ts_s);
  const double h = b / ts_s;  // vel = h (y - z_vel), acc = h (vel - z_acc)
  // u = cx x1 + cz1 z_vel + cz2 z_acc
  const double cx = -(kp_v_per_m + k(0, 0)) - k(0, 1) * h - k(0, 2) * h * h;
  const double cz1 = k(0, 1) * h + k(0, 2) * h * h;
  const double cz2 = k(0, 2) * h;
  core::Mat<double, 5, 5> m{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = d.phi(i, j);
    m(i, 0) = m(i, 0) + d.gamma(i, 0) * cx;
    m(i, 3) = d.gamma(i, 0) * cz1;
    m(i, 4) = d.gamma(i, 0) * cz2;
  }
  m(3, 0) = b;
  m(3, 3) = 1.0 - b;
  m(4, 0) = b * h;
  m(4, 3) = -b * h;
  m(4, 4) = 1.0 - b;
  return m;
}

/// The plant model of a set.
constexpr core::PlantParams plant_of(const ParamSet& p) {
  return {p.plant_kqa_m_per_s_per_v, p.plant_wn_rad_s, p.plant_damping};
}

/// The valve stage of a set (ideal when valve.bandwidth_hz = 0).
constexpr core::ValveParams valve_of(const ParamSet& p) {
  return core::valve_of(p.valve_bandwidth_hz, p.valve_damping);
}

/// Runs the design for p at period ts_s and checks it into r (in place, so
/// a target keeps the ~2 kB result in static storage, off its stack).
/// Pure, constexpr, no heap; design time only (about 10^5 flops).
constexpr void check_design(const ParamSet& p, DesignCheck& r, double ts_s = core::kControlPeriodS) {
  r = DesignCheck{};
  r.param = validate(p);
  if (!r.param.ok()) {
    r.code = DesignCode::kInvalidSet;
    return;
  }
  r.resolved = resolve_design(p, ts_s);
  const double(&fb)[3] = r.resolved.feedback_rad_s;
  const double(&ob)[3] = r.resolved.observer_rad_s;
  const double nyquist = 3.14159265358979323846 / ts_s;
  for (int i = 0; i < 3; ++i)
    if (-fb[i] >= nyquist || -ob[i] >= nyquist) {
      r.code = DesignCode::kPoleBeyondNyquist;
      return;
    }
  r.plant = plant_of(p);
  r.tables = core::make_design(r.plant, ts_s, fb, ob);
  const core::DesignTables& d = r.tables;
  r.config.estimator = static_cast<core::Estimator>(p.design_estimator);
  r.config.design = static_cast<core::Design>(p.design_feedback);
  r.config.kp_v_per_m = static_cast<float>(r.resolved.kp_v_per_m);
  r.config.pf_rad_s = static_cast<float>(p.design_differentiator_bandwidth_rad_s);
  r.config.setpoint_m = static_cast<float>(0.5 * (p.soft_min_m + p.soft_max_m));
  r.config.observer_gain = static_cast<core::ObserverGain>(p.design_observer_gain);
  r.config.design_noise_std_m = static_cast<float>(p.design_kalman_noise_std_m);
  r.config.design_resolution_m = static_cast<float>(p.design_kalman_resolution_m);
  r.config.disturbance_v_rt_hz = static_cast<float>(r.resolved.disturbance_v_rt_hz);

  if (!core::inverse(core::ctrb(d.phi, d.gamma)).ok || !core::inverse(d.ctrb).ok) {
    r.code = DesignCode::kUncontrollable;
    return;
  }
  if (!core::inverse(core::obsv(d.phi, d.c * d.phi)).ok || !core::inverse(d.obsv).ok) {
    r.code = DesignCode::kUnobservable;
    return;
  }
  if (r.config.observer_gain == core::ObserverGain::kKalman) {
    // The Kalman gain replaces the pole-placement Ld everywhere downstream
    // (observer check, margins, noise gain, the step's gains).
    const core::KalmanGain kg = core::design_kalman(
        d.a, d.b, d.phi,
        {p.design_kalman_noise_std_m, p.design_kalman_resolution_m,
         r.resolved.disturbance_v_rt_hz},
        ts_s);
    if (!kg.ok) {
      r.code = DesignCode::kKalmanFailed;
      return;
    }
    r.tables.ld = kg.l;
  }
  const double kp = r.resolved.kp_v_per_m;
  if (!(kp >= static_cast<double>(core::ConfigLimits::kMinKpVPerM) &&
        kp <= static_cast<double>(core::ConfigLimits::kMaxKpVPerM))) {
    r.code = DesignCode::kKpOutOfRange;
    return;
  }
  r.k_used = r.config.design == core::Design::kDiscrete ? d.kd : d.k;
  core::RowVec<double, 3> kpc{};
  kpc(0, 0) = kp;
  r.loop_s = core::eig(d.a - d.b * (d.k + kpc));
  r.observer_s = core::eig(d.a - d.ke * d.c);
  r.loop_z = core::eig(d.phi - d.gamma * (r.k_used + kpc));
  r.observer_z = core::eig(d.phi - d.ld * (d.c * d.phi));
  r.differentiator_z = core::eig(differentiator_loop(
      d, r.k_used, kp, p.design_differentiator_bandwidth_rad_s, ts_s));

  const bool loop_stable = core::max_norm2(r.loop_z) < kUnitCircleNorm2;
  const bool observer_stable = core::max_norm2(r.observer_z) < kUnitCircleNorm2;
  const bool diff_stable = core::max_norm2(r.differentiator_z) < kUnitCircleNorm2;
  const double loop_n2 = core::max_norm2(r.loop_z);
  const double obs_n2 = core::max_norm2(r.observer_z);
  switch (r.config.estimator) {
    case core::Estimator::kMeasured:
      if (!loop_stable) r.code = DesignCode::kLoopUnstable;
      r.slowest_z_norm2 = loop_n2;
      break;
    case core::Estimator::kObserver:
      if (!loop_stable) r.code = DesignCode::kLoopUnstable;
      else if (!observer_stable) r.code = DesignCode::kObserverUnstable;
      r.slowest_z_norm2 = loop_n2 > obs_n2 ? loop_n2 : obs_n2;
      break;
    case core::Estimator::kDifferentiator:
      if (!diff_stable) r.code = DesignCode::kDifferentiatorUnstable;
      r.slowest_z_norm2 = core::max_norm2(r.differentiator_z);
      break;
  }
  // |z|^2 = e^(2 Re(s) Ts): slower than f x reach when |z|^2 > e^(-2 f reach Ts).
  if (r.code == DesignCode::kOk &&
      r.slowest_z_norm2 > core::exp_scalar(-2.0 * p.check_min_dominant_per_wn * r.resolved.reach_rad_s * ts_s))
    r.code = DesignCode::kDominantTooSlow;
  return;
}

/// check_design() returning its result (host, tests, constant expressions).
constexpr DesignCheck check_design(const ParamSet& p, double ts_s = core::kControlPeriodS) {
  DesignCheck r{};
  check_design(p, r, ts_s);
  return r;
}

/// The step gains of an accepted design, in the loop's scalar type, with
/// the set's valve supply limit. Configure time only.
template <class T>
constexpr core::StepGains<T> step_gains(const DesignCheck& c, const ParamSet& p,
                                        double ts_s = core::kControlPeriodS) {
  // tables.ld already holds the observer gain in use (Kalman or poles).
  core::ControllerConfig cfg = c.config;
  cfg.observer_gain = core::ObserverGain::kPoles;
  return core::make_step_gains<T>(cfg, c.tables, ts_s, p.valve_supply_limit_v, valve_of(p));
}

}  // namespace aquaservo::params
