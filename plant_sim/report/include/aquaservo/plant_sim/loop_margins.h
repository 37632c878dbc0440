// Frequency-domain checks of a sampled design: the loop transfer broken at
// the plant input, its gain and phase margins, and the noise gain from
// position-sensor noise to the valve command. Host side (std::complex,
// libm); the design itself and its stability verdict are the firmware's
// constexpr check_design().
#pragma once

#include <complex>
#include <functional>
#include <vector>

#include "aquaservo/core/valve_model.h"
#include "aquaservo/params/design_check.h"

namespace aquaservo::plant_sim {

/// What the judged loop has beyond the design's own model: the valve's
/// second-order stage and whole ticks of delay between the controller's
/// output and the valve (0 or 1). The default is the design's model.
struct LoopPlant {
  core::ValveParams valve{};  ///< ideal when valve.w_rad_s = 0
  int delay_ticks = 0;        ///< 0 or 1
};

/// Return ratio L(e^(j w Ts)) of the sampled loop broken at the plant input
/// (u -> plant -> estimator and law -> -u), for the estimator the design
/// uses; the closed loop's characteristic equation is 1 + L = 0. The
/// observer is fed the controller's own command, as in the firmware.
std::complex<double> loop_return_ratio(const params::DesignCheck& d, double w_rad_s, double ts_s,
                                       const LoopPlant& lp = {});

/// Transfer from position-sensor noise to the valve command, volts per
/// metre, at e^(j w Ts), loop closed.
std::complex<double> noise_to_valve(const params::DesignCheck& d, double w_rad_s, double ts_s,
                                    const LoopPlant& lp = {});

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
LoopMargins loop_margins(const params::DesignCheck& d, double ts_s, const LoopPlant& lp = {});

/// The same sweep for any return ratio L(w) of a loop sampled at ts_s
/// (loop_margins() passes the design's; tests pass hand-computable ones).
LoopMargins sweep_margins(const std::function<std::complex<double>(double w_rad_s)>& return_ratio_at,
                          double ts_s);

/// Noise gains for white position noise of one standard deviation.
struct NoiseGain {
  double valve_v_per_m = 0.0;     ///< RMS valve command per metre RMS noise
  double position_m_per_m = 0.0;  ///< RMS true piston motion per metre RMS noise
};

/// RMS gains (1/pi) int_0^pi |T(e^(j theta))|^2 d theta, square-rooted,
/// by the trapezoid rule on 20000 points.
NoiseGain noise_gain(const params::DesignCheck& d, double ts_s, const LoopPlant& lp = {});

/// Eigenvalues (z) of the whole sampled closed loop: the plant (with the
/// valve stage when lp has one), the delay, and the estimator in use (the
/// observer's 3 states or the differentiator's 2), r = 0, no saturation.
/// States the loop does not have are padded with zero rows: each adds an
/// eigenvalue at z = 0.
std::vector<std::complex<double>> closed_loop_poles(const params::DesignCheck& d, double ts_s,
                                                    const LoopPlant& lp = {});

}  // namespace aquaservo::plant_sim
