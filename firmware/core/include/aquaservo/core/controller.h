// The control core: u = sat( Kp (r - y) - K xh ), xh from one of three
// estimators; when following a moving reference (a profiled move) it is
// u = sat( Kp (r - y) - K (xh - xr) + u_ff ), xr = [r, v, a] and u_ff the
// model-inverse feedforward (feedforward.h). Pure: state in, command out, fixed-size members, no HAL, no
// heap, no libm, no exceptions. The loop shell feeds it SI values.
#pragma once

#include "aquaservo/core/config.h"
#include "aquaservo/core/estimators.h"
#include "aquaservo/core/feedforward.h"
#include "aquaservo/core/gains.h"
#include "aquaservo/core/kalman.h"
#include "aquaservo/core/scalar.h"

namespace aquaservo::core {

/// One tick's input, already converted to SI and validated by the shell.
template <class T>
struct Measurement {
  T position_m;    ///< measured position y
  T velocity_mps;  ///< used by Estimator::kMeasured only
  T accel_mps2;    ///< used by Estimator::kMeasured only
};

/// One tick's output.
template <class T>
struct Command {
  T valve_v;          ///< saturated valve-card voltage
  Vec<T, 3> estimate; ///< the state estimate that produced valve_v
  T innovation_m{};   ///< observer only: y - predicted y before the correction (0 otherwise)
};

/// Gains in the step's scalar type, rounded once from the double design.
template <class T>
struct StepGains {
  RowVec<T, 3> k;                           ///< state feedback, volts per state unit
  T kp_v_per_m;                             ///< outer proportional gain
  T limit_v;                                ///< valve-card saturation
  CurrentObserver<T> observer;              ///< section 5 estimator with its gains
  FilteredDifferentiator<T> differentiator; ///< section 6 estimator with its gains
  bool ok = true;                           ///< false: the Kalman design did not converge
  FeedforwardGains<T> feedforward;          ///< model inverse of the design's plant
  double innovation_var_m2 = 0.0;           ///< Kalman: the design's innovation variance S, m^2 (0: pole placement)
};

/// The Kalman noise model a validated configuration asks for.
constexpr KalmanNoise kalman_noise(const ControllerConfig& cfg) {
  return {static_cast<double>(cfg.design_noise_std_m), static_cast<double>(cfg.design_resolution_m),
          static_cast<double>(cfg.disturbance_v_rt_hz)};
}

/// Builds the step gains for a validated configuration from design tables,
/// saturating at limit_v volts. Runs at configure time (it calls exp_scalar
/// in double), never per tick.
template <class T>
constexpr StepGains<T> make_step_gains(const ControllerConfig& cfg,
                                       const DesignTables& d = kDesign,
                                       double ts_s = kControlPeriodS,
                                       double limit_v = kSupplyLimitV,
                                       const ValveParams& valve = {}) {
  StepGains<T> g{};
  g.k = cast<T>(cfg.design == Design::kDiscrete ? d.kd : d.k);
  g.kp_v_per_m = scalar_from<T>(static_cast<double>(cfg.kp_v_per_m));
  g.limit_v = scalar_from<T>(limit_v);
  g.observer.phi = cast<T>(d.phi);
  g.observer.gamma = cast<T>(d.gamma);
  if (cfg.observer_gain == ObserverGain::kKalman) {
    const KalmanGain kg = design_kalman(d.a, d.b, d.phi, kalman_noise(cfg), ts_s);
    g.observer.l = cast<T>(kg.l);
    g.ok = kg.ok;
    g.innovation_var_m2 = kg.s_m2;
  } else {
    g.observer.l = cast<T>(d.ld);
  }
  const double b = 1.0 - filter_pole(static_cast<double>(cfg.pf_rad_s), ts_s);
  g.differentiator.b = scalar_from<T>(b);
  g.differentiator.gain_per_s = scalar_from<T>(b / ts_s);
  // The feedforward inverts the plant the design is for (and its valve).
  g.feedforward = make_feedforward<T>(d.plant, ts_s, valve);
  return g;
}

/// m's entries in To through double (configure time).
template <class To, class From, std::size_t R, std::size_t C>
constexpr Mat<To, R, C> convert(const Mat<From, R, C>& m) {
  Mat<To, R, C> out{};
  for (std::size_t r = 0; r < R; ++r)
    for (std::size_t c = 0; c < C; ++c) out(r, c) = scalar_from<To>(scalar_to_double(m(r, c)));
  return out;
}

/// Step gains g in another scalar, each value rounded once through double
/// (a parameter set's float gains for a double or fixed-point loop).
template <class To, class From>
constexpr StepGains<To> cast_gains(const StepGains<From>& g) {
  const auto s = [](From x) { return scalar_from<To>(scalar_to_double(x)); };
  StepGains<To> o{};
  o.k = convert<To>(g.k);
  o.kp_v_per_m = s(g.kp_v_per_m);
  o.limit_v = s(g.limit_v);
  o.observer.phi = convert<To>(g.observer.phi);
  o.observer.gamma = convert<To>(g.observer.gamma);
  o.observer.l = convert<To>(g.observer.l);
  o.differentiator.b = s(g.differentiator.b);
  o.differentiator.gain_per_s = s(g.differentiator.gain_per_s);
  o.ok = g.ok;
  o.feedforward = {s(g.feedforward.per_velocity), s(g.feedforward.per_accel), s(g.feedforward.per_jerk)};
  o.innovation_var_m2 = g.innovation_var_m2;
  return o;
}

/// State-feedback position controller of Duarte & Cunha.
/// Not interrupt-safe to share: one instance belongs to one loop.
template <class T>
class Controller {
 public:
  /// cfg must have passed validate(); the caller (loop shell) checks it.
  constexpr explicit Controller(const ControllerConfig& cfg,
                                const StepGains<T>& gains)
      : g_(gains), estimator_(cfg.estimator),
        setpoint_m_(scalar_from<T>(static_cast<double>(cfg.setpoint_m))),
        x0_given_(cfg.observer_x0_given),
        x0_m_(scalar_from<T>(static_cast<double>(cfg.observer_x0_m))) {}

  /// Convenience: gains from the compiled-in nominal design.
  constexpr explicit Controller(const ControllerConfig& cfg)
      : Controller(cfg, make_step_gains<T>(cfg)) {}

  /// Re-primes the estimator at the next sample, as at the first one (the
  /// supervisor's "start from the present position"). --observer-x0
  /// applies to the first start only: before the first step this does
  /// nothing, so a restart requested at the first drive keeps it. Not
  /// interrupt-safe against step().
  constexpr void restart() {
    if (!started_) return;
    started_ = false;
    x0_given_ = false;
  }

  /// New setpoint in metres; validated by the caller against the stroke.
  constexpr void set_setpoint(T r_m) { setpoint_m_ = r_m; }

  /// One control period of the paper's law: estimate, feedback, saturate.
  /// O(1); one branch on the estimator, one for the first sample, two
  /// compares to saturate.
  constexpr Command<T> step(const Measurement<T>& m) { return run<false>(m, nullptr); }

  /// One control period following the reference state ref (position
  /// validated by the caller): the same estimate, the law on the error
  /// state xh - [r, v, a], plus the feedforward of (v, a, j). The setpoint
  /// is not used or changed.
  constexpr Command<T> step(const Measurement<T>& m, const Reference<T>& ref) {
    return run<true>(m, &ref);
  }

 private:
  template <bool kFollow>
  constexpr Command<T> run(const Measurement<T>& m, const Reference<T>* ref) {
    const T y = m.position_m;
    if (!started_) start(y);
    Vec<T, 3> xh;
    switch (estimator_) {
      case Estimator::kObserver: {
        const T innovation = y - g_.observer.xbar(0, 0);
        xh = g_.observer.correct(y);
        const T u = law<kFollow>(y, xh, ref);
        g_.observer.predict(xh, u);  // after u: it adds nothing to the output latency
        return {u, xh, innovation};
      }
      case Estimator::kDifferentiator:
        xh = g_.differentiator.update(y);
        break;
      case Estimator::kMeasured:
        xh(0, 0) = y;
        xh(1, 0) = m.velocity_mps;
        xh(2, 0) = m.accel_mps2;
        break;
    }
    return {law<kFollow>(y, xh, ref), xh};
  }

  // u = sat(Kp (r - y) - K xh), the law of section 4 with v = Kp e; or,
  // following a reference, the same law on the error state xh - xr plus
  // the feedforward: on the model the error then obeys the paper's closed
  // loop with no input, so it stays at zero.
  template <bool kFollow>
  constexpr T law(T y_m, const Vec<T, 3>& xh, const Reference<T>* ref) const {
    if constexpr (kFollow) {
      const T fb = g_.k(0, 0) * (xh(0, 0) - ref->position_m) +
                   g_.k(0, 1) * (xh(1, 0) - ref->velocity_mps) +
                   g_.k(0, 2) * (xh(2, 0) - ref->accel_mps2);
      return saturate(g_.kp_v_per_m * (ref->position_m - y_m) - fb +
                          feedforward_v(g_.feedforward, *ref),
                      g_.limit_v);
    } else {
      (void)ref;
      const T feedback = g_.k(0, 0) * xh(0, 0) + g_.k(0, 1) * xh(1, 0) + g_.k(0, 2) * xh(2, 0);
      return saturate(g_.kp_v_per_m * (setpoint_m_ - y_m) - feedback, g_.limit_v);
    }
  }

  constexpr void start(T y_m) {
    g_.observer.reset(x0_given_ ? x0_m_ : y_m);
    g_.differentiator.reset(y_m);
    started_ = true;
  }

  StepGains<T> g_;
  Estimator estimator_;
  T setpoint_m_;
  bool x0_given_;
  T x0_m_;
  bool started_ = false;
};

}  // namespace aquaservo::core
