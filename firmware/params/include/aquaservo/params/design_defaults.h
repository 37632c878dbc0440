// The design's defaults relative to the plant: the paper's poles and Kp,
// tuned for its plant (Kqa = 0.01 m/(s V), wn = 180 rad/s), scaled to the
// plant of a parameter set.
//
// Every pole scales with lambda = wn / 180 (the paper's design is a shape
// in units of wn), capped where the fastest default pole, the observer's
// -800 lambda, would pass 0.8 x the Nyquist frequency pi / Ts (wn = 565.5
// rad/s at 1 kHz): beyond that the sampling rate, not the plant, binds. Kp keeps the loop gain of
// the paper's closed loop in the same units: with K placing the scaled
// poles, det(sI - A + B (K + Kp C)) = s^3 + 400 lambda s^2 + 3e4 lambda^2 s
// + Kqa wn^2 Kp, so Kqa wn^2 Kp = 0.01 180^2 2500 lambda^3 scales the
// paper's closed loop (poles -43.9 +- 25.8j, -312 rad/s) by lambda. For the
// paper's plant lambda = 180/180 = 1 and 0.01/Kqa = 1 exactly, so each
// default is exactly the paper's value (every golden hash stays).
//
// The Kalman design's process noise (an equivalent disturbance at the
// valve input) defaults to the paper's 1e-3 V/sqrt(Hz) at its Kqa as the
// same velocity disturbance, 1e-5 (m/s)/sqrt(Hz): 1e-3 x (0.01 / Kqa). A
// plant with a 4.7x larger Kqa (table_125_water) otherwise gets a Kalman
// gain 4.7x too eager for its own sensor noise, and its gain margin falls
// to 3.5 dB (docs/design.md, "Default poles and Kp").
//
// The design's reach, min(wn, the sampling cap 180 x lambda_max = 565.5
// rad/s, the valve's 2 pi bandwidth_hz), is what the check's dominant-pole
// rule measures against: a loop cannot be asked to be faster than its
// plant, its sampling rate or its valve.
//
// A field holding kAuto ("auto" in a file) takes its default; any other
// value is the user's and is used as given. Pure, constexpr, no libm.
#pragma once

#include "aquaservo/params/param_set.h"

namespace aquaservo::params {

/// The paper's plant, which its poles and Kp were tuned for.
inline constexpr double kPaperWnRadS = 180.0;
/// The paper's velocity gain Kqa, m/(s V).
inline constexpr double kPaperKqaMPerSPerV = 0.01;
/// The paper's outer gain (the project's choice for it, docs/design.md), V/m.
inline constexpr double kPaperKpVPerM = 2500.0;
/// The paper's state-feedback poles, rad/s, in field order (pole1..3).
inline constexpr double kPaperFeedbackPolesRadS[3] = {-100.0, -300.0, 0.0};
/// The paper's observer poles, rad/s, in field order.
inline constexpr double kPaperObserverPolesRadS[3] = {-600.0, -700.0, -800.0};
/// The fastest default pole stays within this fraction of Nyquist.
inline constexpr double kFastestDefaultPoleOfNyquist = 0.8;
/// The paper's Kalman process-noise density at its Kqa, V/sqrt(Hz).
inline constexpr double kPaperDisturbanceVRtHz = 1e-3;

/// The poles and Kp a set designs with, and which of them were given.
struct ResolvedDesign {
  double feedback_rad_s[3] = {};  ///< state-feedback poles used
  double observer_rad_s[3] = {};  ///< observer poles used
  double kp_v_per_m = 0.0;        ///< outer gain used
  bool feedback_given[3] = {};    ///< true: the set's value; false: the default
  bool observer_given[3] = {};
  bool kp_given = false;
  double scale = 1.0;             ///< lambda the defaults use
  bool scale_capped = false;      ///< lambda is the sampling-rate cap, not wn/180
  double disturbance_v_rt_hz = kPaperDisturbanceVRtHz;  ///< Kalman process noise used
  bool disturbance_given = false; ///< true: the set's value; false: the default
  double reach_rad_s = kPaperWnRadS;  ///< design_reach_rad_s() of the set
};

/// lambda for the set's plant at period ts_s (see above).
constexpr double default_scale(const ParamSet& p, double ts_s, bool* capped = nullptr) {
  const double cap = kFastestDefaultPoleOfNyquist * (3.14159265358979323846 / ts_s) /
                     -kPaperObserverPolesRadS[2];
  const double lambda = p.plant_wn_rad_s / kPaperWnRadS;
  if (capped != nullptr) *capped = lambda > cap;
  return lambda > cap ? cap : lambda;
}

/// The fastest the loop can be asked to be, rad/s: the smallest of wn, the
/// sampling cap (180 x the largest lambda) and the valve's 2 pi f (when it
/// has dynamics).
constexpr double design_reach_rad_s(const ParamSet& p, double ts_s) {
  const double cap = kFastestDefaultPoleOfNyquist * (3.14159265358979323846 / ts_s) /
                     -kPaperObserverPolesRadS[2] * kPaperWnRadS;
  double r = p.plant_wn_rad_s < cap ? p.plant_wn_rad_s : cap;
  const double wv = 2.0 * 3.14159265358979323846 * p.valve_bandwidth_hz;
  if (wv > 0.0 && wv < r) r = wv;
  return r;
}

/// Resolves every kAuto field of p to its plant-relative default.
constexpr ResolvedDesign resolve_design(const ParamSet& p, double ts_s) {
  ResolvedDesign r{};
  r.scale = default_scale(p, ts_s, &r.scale_capped);
  const double fb[3] = {p.design_feedback_pole1_rad_s, p.design_feedback_pole2_rad_s,
                        p.design_feedback_pole3_rad_s};
  const double ob[3] = {p.design_observer_pole1_rad_s, p.design_observer_pole2_rad_s,
                        p.design_observer_pole3_rad_s};
  for (int i = 0; i < 3; ++i) {
    r.feedback_given[i] = fb[i] != kAuto;
    r.observer_given[i] = ob[i] != kAuto;
    r.feedback_rad_s[i] = r.feedback_given[i] ? fb[i] : kPaperFeedbackPolesRadS[i] * r.scale;
    r.observer_rad_s[i] = r.observer_given[i] ? ob[i] : kPaperObserverPolesRadS[i] * r.scale;
  }
  r.reach_rad_s = design_reach_rad_s(p, ts_s);
  r.disturbance_given = p.design_kalman_disturbance_v_rt_hz != kAuto;
  r.disturbance_v_rt_hz = r.disturbance_given
                              ? p.design_kalman_disturbance_v_rt_hz
                              : kPaperDisturbanceVRtHz * (kPaperKqaMPerSPerV / p.plant_kqa_m_per_s_per_v);
  r.kp_given = p.design_kp_v_per_m != kAuto;
  // Kqa wn^2 Kp = Kqa0 wn0^2 Kp0 lambda^3; each ratio is exactly 1 for the
  // paper's plant.
  const double w = kPaperWnRadS / p.plant_wn_rad_s;
  r.kp_v_per_m = r.kp_given ? p.design_kp_v_per_m
                            : kPaperKpVPerM * (kPaperKqaMPerSPerV / p.plant_kqa_m_per_s_per_v) *
                                  (r.scale * r.scale * r.scale) * (w * w);
  return r;
}

}  // namespace aquaservo::params
