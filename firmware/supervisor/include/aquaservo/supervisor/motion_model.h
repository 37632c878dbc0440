// The supervision observer (issue 16): a model of the plant that runs
// beside whatever estimator the controller uses and trusts the valve
// command, not the sensor. Its velocity and acceleration are driven by the
// command alone (the valve and column, x2' = x3, x3' = -wn^2 x2 - 2 delta
// wn x3 + Kqa wn^2 u), so a frozen, offset or noisy reading cannot pull
// them; only its position is corrected, slowly, by the measurement. What
// the command must have produced on this plant is then checked against
// what the sensor reports:
//   - residual e = y - predicted y against a bound b that grows with the
//     model's own travel (gain uncertainty) and its change of speed (lag
//     uncertainty) and decays as the correction does, plus a noise floor;
//   - travel since the code last changed (frozen sensor);
//   - the model's velocity sign (valve direction).
// Coefficients come from the design the loop runs (configure time, double,
// + - * / only); step() is a few float multiplies, no libm, no division.
#pragma once

#include <cstdint>

#include "aquaservo/core/controller.h"
#include "aquaservo/core/model.h"
#include "aquaservo/core/scalar.h"
#include "aquaservo/core/linalg.h"

namespace aquaservo::supervisor {

/// Correction gain of the model's position per tick: the residual decays
/// by (1 - kModelCorrection) a tick (50-tick memory). A jammed piston
/// under a command of u leaves a residual of Kqa u Ts / 0.02, past its
/// bound (half of it) and the 85 um floor from 0.34 V on; the fast channel
/// below keeps offsets visible during moves (docs/supervisor.md,
/// "Supervision observer").
inline constexpr float kModelCorrection = 0.02f;

/// Correction gain of the second, fast position channel: 0.3 a tick. Its
/// bound forgets the model's gain error within a few ticks, so a 0.5 mm
/// offset stands out even at the profile's 0.09 m/s (where the slow
/// channel's bound is 0.6 mm); the slow channel keeps the jams.
inline constexpr float kFastCorrection = 0.3f;

/// The fast channel's bound grows at this multiple of the slow one's: over
/// its 3-tick memory the plant spread's different ringing (wn +-20 %,
/// delta +-50 %) is not yet averaged out (calibrated on the fault-free
/// sweep; at 0.09 m/s the bound stays 0.2 mm + the floor).
inline constexpr float kFastBoundScale = 2.0f;

/// Relative gain uncertainty the bound allows: the accepted plant range is
/// Kqa +-20 % (aquasim's --kqa-scale sweep); 50 % leaves a margin for the
/// wn and delta spread's different ringing and for the nonlinear valve
/// and cylinder (flow under load, the 1 m oil lift of docs/cylinders at
/// full speed: calibrated on the fault-free sweep and test_stroke_axes).
inline constexpr double kModelGainError = 0.5;

/// Sensor latency the bound allows, seconds: the SSI transducer's accepted
/// 0..1000 us sampling latency (sensor_options, --ssi-latency-us).
inline constexpr double kSensorLatencyS = 1.0e-3;

/// What the loop's configure() hands the supervisor about the design it
/// runs: the model and the rates the monitors derive their thresholds from.
struct PlantModel {
  bool valid = false;  ///< false: no model (the monitors that need it do not run)
  float p_v = 0.0f, p_a = 0.0f, p_u = 0.0f;  ///< position row of Phi and Gamma (x1 += p_v v + p_a a + p_u u)
  float v_v = 0.0f, v_a = 0.0f, v_u = 0.0f;  ///< velocity row
  float a_v = 0.0f, a_a = 0.0f, a_u = 0.0f;  ///< acceleration row
  float gain_error = 0.0f;   ///< kModelGainError
  float lag_error_s = 0.0f;  ///< lag uncertainty: 1.25 x 2 delta / wn (delta +-50 %, wn +-20 %) + kSensorLatencyS
  float speed_per_v = 0.0f;  ///< Kqa, m/s per volt (the valve-direction monitor's minimum speed)
  float follow_rate_per_tick = 0.0f;  ///< following tube: fraction of the slowest closed-loop mode, per tick
  float design_noise_m = 0.0f;        ///< the noise a Kalman design assumed (0: none)
};

/// Square root for configure time (Newton from a power-of-4 start); x >= 0.
constexpr double model_sqrt(double x) {
  if (!(x > 0.0)) return 0.0;
  double r = 1.0;
  while (r * r > x) r *= 0.5;
  while (r * r * 4.0 < x) r *= 2.0;
  for (int i = 0; i < 60; ++i) r = 0.5 * (r + x / r);
  return r;
}

/// Largest eigenvalue magnitude of the closed loop the firmware runs,
/// Phi - Gamma (K + Kp C) (state feedback on the true state: the
/// estimator's faster dynamics left out): the real root of the cubic by
/// bisection, the other two from the deflated quadratic. >= 1: unstable.
template <class S>
constexpr double slowest_mode_radius(const core::StepGains<S>& g) {
  // (Gains over any step scalar, read as double at configure time: the
  // float loop's and the fixed-point loop's give the same model.)
  const auto d = [](S x) { return core::scalar_to_double(x); };
  core::Mat<double, 3, 3> m{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m(i, j) = d(g.observer.phi(i, j)) - d(g.observer.gamma(i, 0)) * (d(g.k(0, j)) + (j == 0 ? d(g.kp_v_per_m) : 0.0));
  const double c2 = -(m(0, 0) + m(1, 1) + m(2, 2));
  const double c1 = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) + m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0) +
                    m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
  const double c0 = -(m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
                      m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
                      m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0)));
  const auto mag = [](double x) { return x < 0.0 ? -x : x; };
  const auto p = [&](double z) { return ((z + c2) * z + c1) * z + c0; };
  const double big = mag(c2) > mag(c1) ? (mag(c2) > mag(c0) ? mag(c2) : mag(c0)) : (mag(c1) > mag(c0) ? mag(c1) : mag(c0));
  double lo = -(1.0 + big), hi = 1.0 + big;  // p(lo) < 0 < p(hi)
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (p(mid) < 0.0 ? lo : hi) = mid;
  }
  const double r1 = 0.5 * (lo + hi);
  const double b1 = c2 + r1, b0 = c1 + r1 * b1;  // z^2 + b1 z + b0
  const double disc = b1 * b1 - 4.0 * b0;
  double pair = 0.0;
  if (disc < 0.0) {
    pair = model_sqrt(b0);
  } else {
    const double q = model_sqrt(disc);
    pair = mag(-b1 + q) > mag(-b1 - q) ? 0.5 * mag(-b1 + q) : 0.5 * mag(-b1 - q);
  }
  return mag(r1) > pair ? mag(r1) : pair;
}

/// Fraction of the slowest closed-loop mode's decay per tick the following
/// tube moves at: 0.5 covers Kqa -20 % (the mode's rate scales with the
/// loop gain) and the third-order start of the response.
inline constexpr double kFollowRateFraction = 0.5;

/// The model of the design the step gains g were made from (configure
/// time): Phi and Gamma as the controller's observer has them, Kqa and the
/// lag 2 delta / wn from the velocity's step response of that model (2000
/// ticks: the area between it and its final value is the lag), the tube
/// rate from slowest_mode_radius(). design_noise_m: the noise a Kalman
/// design assumed, 0 otherwise.
template <class S>
constexpr PlantModel plant_model(const core::StepGains<S>& g, double design_noise_m) {
  PlantModel m{};
  const auto phi = [&g](int i, int j) { return static_cast<float>(core::scalar_to_double(g.observer.phi(i, j))); };
  const auto gam = [&g](int i) { return static_cast<float>(core::scalar_to_double(g.observer.gamma(i, 0))); };
  m.p_v = phi(0, 1), m.p_a = phi(0, 2), m.p_u = gam(0);
  m.v_v = phi(1, 1), m.v_a = phi(1, 2), m.v_u = gam(1);
  m.a_v = phi(2, 1), m.a_a = phi(2, 2), m.a_u = gam(2);
  // Unit step of the command through the velocity and acceleration rows.
  double v = 0.0, a = 0.0, area = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double vn = m.v_v * v + m.v_a * a + m.v_u;
    const double an = m.a_v * v + m.a_a * a + m.a_u;
    v = vn, a = an;
    area += v;
  }
  if (!(v > 0.0)) return m;  // not a plant this model can supervise
  const double ts_s = core::kControlPeriodS;
  const double lag_s = (2000.0 - area / v) * ts_s;  // integral of (1 - v(t) / v_final)
  m.valid = true;
  m.gain_error = static_cast<float>(kModelGainError);
  // delta +-50 % and wn +-20 %: the lag 2 delta / wn lies in [0.42, 1.88]
  // of its nominal value; 0.875 of it covers both ends, 1.25 leaves a
  // margin for the ringing's shape.
  m.lag_error_s = static_cast<float>(1.25 * (lag_s > 0.0 ? lag_s : -lag_s) + kSensorLatencyS);
  m.speed_per_v = static_cast<float>(v);
  const double radius = slowest_mode_radius(g);
  m.follow_rate_per_tick = static_cast<float>(radius < 1.0 ? kFollowRateFraction * (1.0 - radius) : 0.0);
  m.design_noise_m = static_cast<float>(design_noise_m);
  return m;
}

/// One tick of the model, computed before it is kept (Monitors keeps it).
struct ModelTick {
  float p_m = 0.0f, v_mps = 0.0f, a_mps2 = 0.0f;  ///< the corrected state after this tick
  float residual_m = 0.0f;  ///< y - predicted y
  float bound_m = 0.0f;     ///< model-error bound of the residual (without the noise floor)
  float fast_p_m = 0.0f;        ///< the fast channel's corrected position
  float fast_residual_m = 0.0f; ///< y - the fast channel's predicted y
  float fast_bound_m = 0.0f;    ///< its bound
  float travel_m = 0.0f;    ///< the model's travel this tick, metres (signed)
};

/// The model's state; interrupt-safe to read, one writer.
struct MotionModel {
  float p_m = 0.0f, v_mps = 0.0f, a_mps2 = 0.0f;  ///< position (corrected), velocity, acceleration
  float bound_m = 0.0f;                            ///< model-error bound of the residual
  float fast_p_m = 0.0f;      ///< the fast channel's position
  float fast_bound_m = 0.0f;  ///< the fast channel's bound

  /// A tick with the valve closed: the position is where the reading is
  /// (nothing to check it against), the velocity and acceleration ring
  /// down as the model's column does with no command. So after a fault
  /// reaction the model does not take a piston that still coasts for one
  /// at rest when the valve is driven again.
  constexpr void coast(const PlantModel& c, float y_m) {
    const float v = c.v_v * v_mps + c.v_a * a_mps2;
    a_mps2 = c.a_v * v_mps + c.a_a * a_mps2;
    v_mps = v;
    p_m = y_m;
    fast_p_m = y_m;
    bound_m = 0.0f;
    fast_bound_m = 0.0f;
  }

  /// The tick after command u_v was held for one period, measured y_m.
  constexpr ModelTick step(const PlantModel& c, float u_v, float y_m) const {
    ModelTick t{};
    const float dp = c.p_v * v_mps + c.p_a * a_mps2 + c.p_u * u_v;
    t.v_mps = c.v_v * v_mps + c.v_a * a_mps2 + c.v_u * u_v;
    t.a_mps2 = c.a_v * v_mps + c.a_a * a_mps2 + c.a_u * u_v;
    const float predicted_m = p_m + dp;
    t.residual_m = y_m - predicted_m;
    t.p_m = predicted_m + kModelCorrection * t.residual_m;
    t.travel_m = dp;
    const float dv = t.v_mps - v_mps;
    const float grow_m = c.gain_error * __builtin_fabsf(dp) + c.lag_error_s * __builtin_fabsf(dv);
    t.bound_m = (1.0f - kModelCorrection) * bound_m + grow_m;
    const float fast_predicted_m = fast_p_m + dp;
    t.fast_residual_m = y_m - fast_predicted_m;
    t.fast_p_m = fast_predicted_m + kFastCorrection * t.fast_residual_m;
    t.fast_bound_m = (1.0f - kFastCorrection) * fast_bound_m + kFastBoundScale * grow_m;
    return t;
  }

  /// Keeps tick t.
  constexpr void keep(const ModelTick& t) {
    p_m = t.p_m;
    v_mps = t.v_mps;
    a_mps2 = t.a_mps2;
    bound_m = t.bound_m;
    fast_p_m = t.fast_p_m;
    fast_bound_m = t.fast_bound_m;
  }
};

}  // namespace aquaservo::supervisor
