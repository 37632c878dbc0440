// A run's per-tick record, its summary figures and its CSV form.
#pragma once

#include <cstdint>
#include <ostream>
#include <vector>

namespace aquaservo::plant_sim {

/// One tick k: state at t_k = k Ts and the command computed from it.
struct TraceRow {
  double t_s;
  double r_m;         ///< setpoint
  double y_m;         ///< position as the firmware read it (ADC code in metres)
  double x[3];        ///< true plant state at t_k
  double xh[3];       ///< estimate that produced u
  double u_v;         ///< applied, saturated valve voltage
  std::int32_t valve_code;  ///< DAC code written by the firmware
};

/// Rows k = 0..N of one run.
struct Trace {
  std::vector<TraceRow> rows;
};

/// Figures of merit printed after a run.
struct Summary {
  bool settled;                    ///< stayed in the 2 % band to the end
  double settling_time_s;          ///< first time after which |r - x1| <= 2 % of the step
  double overshoot_pct;            ///< peak beyond the setpoint, % of the step
  double saturation_time_s;        ///< time with |u| at the 10 V limit
  double final_error_m;            ///< r - x1 at the last row
  double max_position_est_error_m; ///< max |x1 - xh1|
  double max_velocity_est_error_mps;  ///< max |x2 - xh2|
  double iae_velocity_est_m;       ///< integral of |x2 - xh2| dt (metres)
  // Valve activity after settling (valve_activity.h, activity_window_start()).
  double activity_from_s;          ///< window start: settling time, else half the run
  double u_std_v;                  ///< std of u in the window, V
  double u_peak_to_peak_v;         ///< peak-to-peak of u in the window, V
  double valve_travel_v_per_s;     ///< sum |du| per second in the window, V/s
  double position_jitter_m;        ///< std of x1 in the window, m
};

/// Computes the summary; start_m is the position before the step.
Summary summarize(const Trace& trace, double start_m);

/// Max |r - x1| over the rows with from_s <= t < to_s.
double max_tracking_error(const Trace& trace, double from_s, double to_s);

/// Peak-to-peak of x1 over the rows with from_s <= t < to_s: the size of a
/// residual oscillation.
double peak_to_peak(const Trace& trace, double from_s, double to_s);

/// Writes the header t,r,y,x1,x2,x3,xh1,xh2,xh3,u and one row per tick,
/// every value with 17 significant digits (round-trips exactly).
void write_csv(std::ostream& out, const Trace& trace);

/// One-line human summary.
void print_summary(std::ostream& out, const Summary& s);

/// FNV-1a 64 over the IEEE-754 double bits of the applied voltages u_v: any numeric
/// change in the loop changes it.
std::uint64_t command_hash(const Trace& trace);

}  // namespace aquaservo::plant_sim
