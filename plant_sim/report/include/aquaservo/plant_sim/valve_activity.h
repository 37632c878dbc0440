// What the valve is asked to do once the step is over: the measure of how
// much sensor noise turns into valve chatter (wear, heat, a humming
// cylinder). A result of every run, not a side effect.
#pragma once

#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::plant_sim {

/// Valve command and position statistics over the rows with t >= from_s.
struct ValveActivity {
  double from_s = 0.0;             ///< window start, s
  double u_std_v = 0.0;            ///< standard deviation of u, V
  double u_peak_to_peak_v = 0.0;   ///< max u - min u, V
  double travel_v_per_s = 0.0;     ///< valve travel: sum |u[k] - u[k-1]| per second, V/s
  double position_jitter_m = 0.0;  ///< standard deviation of the true position x1, m
  int rows = 0;                    ///< rows in the window (0: every figure is 0)
};

/// Statistics of u and x1 over t >= from_s. Travel sums the differences
/// between consecutive rows inside the window, divided by their span.
ValveActivity valve_activity(const Trace& trace, double from_s);

/// The window the run summary uses: the later of the 2 % settling time
/// and the run's midpoint. At the settling instant u still carries the
/// transient's tail (the dominant poles decay in about 23 ms), which is not
/// chatter; the midpoint of a 1 s run is the "after 0.5 s". A run
/// that never settles is judged on its second half.
double activity_window_start(const Trace& trace, const Summary& s);

}  // namespace aquaservo::plant_sim
