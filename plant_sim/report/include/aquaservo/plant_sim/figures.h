// Turns traces and loci into plot panels (the paper's figure layouts).
#pragma once

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/analysis.h"
#include "aquaservo/plant_sim/svg.h"
#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::plant_sim {

/// Position with setpoint, tracking error r - x1, valve command (Figs. 3-4);
/// each panel title starts with prefix (e.g. "Long step: "); the valve
/// legend names the command's limit, valve_limit_v (a parameter set's
/// valve.supply_limit_v; 10 V for the paper's card).
std::vector<Panel> response_panels(const Trace& t, const std::string& prefix = "",
                                   double valve_limit_v = 10.0);

/// True states against the estimates the controller used (Figs. 5-8, 12, ...).
/// initial_estimate (3 states, or null): the estimator's state before its
/// first correction, drawn at t = 0 ahead of row 0 (which holds the
/// estimate after it), so a run from a wrong initial state starts there.
/// Each axis shows the true state: an estimate spanning more than
/// kEstimateClipRatio times the true state's range is clipped to that
/// range (with margins) and the panel says so, with the estimate's peak.
std::vector<Panel> state_panels(const Trace& t, const std::string& estimate_label,
                                const double* initial_estimate = nullptr);

/// Estimation errors x - xh for each state (Figs. 10-11, 15-16, 20-21);
/// initial_estimate as for state_panels (the error before the first correction).
std::vector<Panel> estimation_error_panels(const Trace& t, const double* initial_estimate = nullptr);

/// How much wider than the true state an estimate may range before its
/// panel is clipped to the true state (state_panels).
inline constexpr double kEstimateClipRatio = 5.0;

/// Tracking error r - x1 of the short and long runs in one panel each
/// (Figs. 6b, 9, 14, 19); with nominal runs given (both or neither), each
/// panel also shows the nominal run's error, dashed, labelled nominal_label.
std::vector<Panel> tracking_error_panels(const Trace& short_run, const Trace& long_run,
                                         const Trace* nominal_short = nullptr,
                                         const Trace* nominal_long = nullptr,
                                         const std::string& nominal_label = "");

/// p with its x axis fixed to [x_min_s, x_max_s] and note appended to its
/// title: a zoomed copy of a panel (the observer's first milliseconds).
Panel zoomed(Panel p, double x_min_s, double x_max_s, const std::string& note);

/// A marked gain on a root locus: its closed-loop poles, drawn as symbols.
struct LocusMark {
  std::string label;  ///< legend text, e.g. "Kp = 2500 V/m (design)"
  std::vector<std::complex<double>> poles;
  std::string symbol = "s";
  std::string color = "#2ca02c";
};

/// Root locus: each branch as a line (poles followed from gain to gain),
/// the open-loop poles (zero gain) as large crosses, and the marks (each
/// pole checked to lie on a branch: Series::on_curve).
Panel locus_panel(const std::string& title, const std::vector<LocusPoint>& locus,
                  const std::vector<LocusMark>& marks = {});

/// The lowest gain in [lo, hi] at which a closed-loop pole crosses into the
/// right half plane (poles at the origin ignored), by scanning n log-spaced
/// gains and bisecting; NAN if none does.
double imaginary_axis_crossing(const std::function<std::vector<std::complex<double>>(double)>& poles_at,
                               double lo, double hi, int n = 400);

/// Of the poles at the crossing gain, the ones on the imaginary axis: the
/// complex poles whose real part is within tol_rad_s of zero (one per
/// crossing branch; the real poles and the others left of the axis are not
/// crossings and are not returned).
std::vector<std::complex<double>> crossing_poles(const std::vector<std::complex<double>>& poles,
                                                 double tol_rad_s = 0.01);

}  // namespace aquaservo::plant_sim
