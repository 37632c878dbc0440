// Frequency response of the closed loop (y/r) and of the plant (y/u) from
// a stepped-sine experiment: the plan of excitation frequencies (each a
// whole number of periods in a whole number of ticks), the reduction of a
// recorded window by correlation (one DFT bin at the excitation frequency),
// and the design's model of both responses to overlay. Host side.
// `aquasim freqresp` runs it in SIL (docs/technician.md, "Frequency response").
#pragma once

#include <complex>
#include <cstdint>
#include <vector>

#include "aquaservo/params/design_check.h"
#include "aquaservo/plant_sim/loop_margins.h"

namespace aquaservo::plant_sim {

/// One excitation frequency of the plan: `cycles` whole periods fill
/// exactly `window_ticks` ticks, so f_hz = cycles / (window_ticks Ts).
struct ExcitationPoint {
  double f_hz = 0.0;
  int cycles = 0;
  std::int64_t window_ticks = 0;
};

/// n log-spaced frequencies from f_min_hz to f_max_hz, each moved to the
/// nearest frequency that puts whole periods (at least min_cycles) in a
/// window of at least min_window_s. Frequencies strictly increase.
std::vector<ExcitationPoint> excitation_plan(double f_min_hz, double f_max_hz, int n, int min_cycles,
                                             double min_window_s, double ts_s);

/// The complex amplitude of x at frequency f_hz over the samples given
/// (x[i] taken at i Ts): (2/N) sum x[i] e^(-j 2 pi f i Ts). Over whole
/// periods a constant or another whole-period harmonic adds nothing.
std::complex<double> correlate(const std::vector<double>& x, double f_hz, double ts_s);

/// One measured point: the ratios of the correlations.
struct ResponsePoint {
  double f_hz = 0.0;
  std::complex<double> closed_loop;  ///< Y/R
  std::complex<double> plant;        ///< Y/U
  std::complex<double> command;      ///< U/R: volts of command per metre of reference
};

/// Reduces one window of reference r, position y and command u.
ResponsePoint reduce_window(const std::vector<double>& r, const std::vector<double>& y,
                            const std::vector<double>& u, double f_hz, double ts_s);

/// The design's model of both responses at f_hz: the plant P(z) of the
/// judged loop lp (the loop check's valve and delay, loop_margins.h), and
/// the closed loop y/r = P Cr / (1 + L) where Cr is the law's transfer from
/// a streamed sine reference (Kp, the state feedback on [r, v, a] and the
/// model feedforward of the set's valve; through the observer when the
/// design uses it). Valid for the observer and the differentiator.
ResponsePoint model_response(const params::DesignCheck& d, const LoopPlant& lp, double f_hz, double ts_s);

/// 20 log10 |h|.
double gain_db(std::complex<double> h);

/// The phase of h in degrees, moved by whole turns to lie within 180 deg
/// of near_deg (unwrapping along a sweep).
double phase_deg_near(std::complex<double> h, double near_deg);

}  // namespace aquaservo::plant_sim
