// Frequency-domain checks of a sampled design: the loop transfer broken at
// the plant input, its gain and phase margins, and the noise gain from
// position-sensor noise to the valve command. Host side (std::complex,
// libm); the design itself and its stability verdict are the firmware's
// constexpr check_design().
#pragma once

#include <complex>

#include "aquaservo/params/design_check.h"

namespace aquaservo::plant_sim {

/// Return ratio L(e^(j w Ts)) of the sampled loop broken at the plant input
/// (u -> plant -> estimator and law -> -u), for the estimator the design
/// uses; the closed loop's characteristic equation is 1 + L = 0. The
/// observer is fed the controller's own command, as in the firmware.
std::complex<double> loop_return_ratio(const params::DesignCheck& d, double w_rad_s, double ts_s);

/// Transfer from position-sensor noise to the valve command, volts per
/// metre, at e^(j w Ts), loop closed.
std::complex<double> noise_to_valve(const params::DesignCheck& d, double w_rad_s, double ts_s);

/// Stability margins of the loop at the plant input.
struct LoopMargins {
  bool has_gain_margin = false;   ///< a phase crossover (-180 deg) with |L| < 1 exists
  double gain_margin = 0.0;       ///< factor the loop gain may grow by, 1/|L| there
  double phase_crossover_rad_s = 0.0;
  bool has_phase_margin = false;  ///< a gain crossover (|L| = 1) exists
  double phase_margin_deg = 0.0;  ///< 180 + angle L at the gain crossover (smallest)
  double gain_crossover_rad_s = 0.0;
};

/// Margins from a sweep of 20000 log-spaced frequencies between 0.1 rad/s
/// and just below Nyquist, each crossing refined by bisection, plus the
/// Nyquist frequency itself (where L is real).
LoopMargins loop_margins(const params::DesignCheck& d, double ts_s);

/// Noise gains for white position noise of one standard deviation.
struct NoiseGain {
  double valve_v_per_m = 0.0;     ///< RMS valve command per metre RMS noise
  double position_m_per_m = 0.0;  ///< RMS true piston motion per metre RMS noise
};

/// RMS gains (1/pi) int_0^pi |T(e^(j theta))|^2 d theta, square-rooted,
/// by the trapezoid rule on 20000 points.
NoiseGain noise_gain(const params::DesignCheck& d, double ts_s);

}  // namespace aquaservo::plant_sim
