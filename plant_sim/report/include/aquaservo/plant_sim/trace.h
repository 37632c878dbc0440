// A run's per-tick record, its summary figures and its CSV form.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

namespace aquaservo::plant_sim {

/// One tick k: state at t_k = k Ts and the command computed from it.
struct TraceRow {
  double t_s;
  double r_m;         ///< reference position the controller followed at t_k (the setpoint of a step)
  double y_m;         ///< position as the firmware read it (ADC code in metres)
  double x[3];        ///< true plant state at t_k
  double xh[3];       ///< estimate that produced u
  double u_v;         ///< applied, saturated valve voltage
  std::int32_t valve_code;  ///< DAC code written by the firmware
  double r_v;         ///< reference velocity at t_k (0 for a step)
  double r_a;         ///< reference acceleration at t_k (0 for a step)
  // Supervised runs only (0 otherwise); not in the CSV.
  std::uint8_t state;        ///< supervisor::DeviceState after the tick
  std::uint16_t status_word; ///< supervisor status word
  std::uint8_t fault_taken;  ///< supervisor::FaultCode that entered FAULT_REACTION, 0 if none
};

/// Rows k = 0..N of one run.
struct Trace {
  std::vector<TraceRow> rows;
  bool reference_rates = false;  ///< a moving reference: the CSV adds rv, ra
};

/// Figures of merit printed after a run.
struct Summary {
  bool settled;                    ///< stayed in the band to the end
  double settling_time_s;          ///< first time after which |target - x1| <= band (2 % of the step, >= 0.1 mm)
  double overshoot_pct;            ///< peak beyond the setpoint, % of the step
  double saturation_time_s;        ///< time with |u| at the 10 V limit
  double final_error_m;            ///< target - x1 at the last row
  double max_position_est_error_m; ///< max |x1 - xh1|
  double max_velocity_est_error_mps;  ///< max |x2 - xh2|
  double iae_velocity_est_m;       ///< integral of |x2 - xh2| dt (metres)
  // Valve activity after settling (valve_activity.h, activity_window_start()).
  double activity_from_s;          ///< window start: later of settling time and half the run
  double u_std_v;                  ///< std of u in the window, V
  double u_peak_to_peak_v;         ///< peak-to-peak of u in the window, V
  double valve_travel_v_per_s;     ///< sum |du| per second in the window, V/s
  double position_jitter_m;        ///< std of x1 in the window, m
  double max_following_error_m;    ///< max |r(t_k) - x1| over the run (r moving or not)
};

/// Computes the summary of the whole trace as one move from start_m to
/// target_m (move_metrics.h: band 2 % of the move, at least 0.1 mm).
/// Saturation here is |u| at the card's 10 V; run_metrics.h judges a run
/// of any kind (segments, sine, fault, a parameter set's valve limit).
Summary summarize(const Trace& trace, double start_m, double target_m);

/// summarize() against the last row's reference: the setpoint of an
/// unsupervised step, whose r never moves.
Summary summarize(const Trace& trace, double start_m);

/// Max |r - x1| over the rows with from_s <= t < to_s.
double max_tracking_error(const Trace& trace, double from_s, double to_s);

/// Peak-to-peak of x1 over the rows with from_s <= t < to_s: the size of a
/// residual oscillation.
double peak_to_peak(const Trace& trace, double from_s, double to_s);

/// Columns of the CSV that hold firmware values (floats, widened): r, y,
/// xh1..xh3. The others (t, x1..x3, u) are host doubles.
inline constexpr bool kCsvFloatColumn[10] = {false, true, true, false, false, false,
                                             true, true, true, false};

/// Writes the header t,r,y,x1,x2,x3,xh1,xh2,xh3,u (then rv,ra, firmware
/// floats, when trace.reference_rates) and one row per tick,
/// each value as the shortest text that round-trips (std::to_chars): a
/// double column read as double, a firmware column (kCsvFloatColumn) read
/// as float, gives back exactly the traced value.
void write_csv(std::ostream& out, const Trace& trace);

/// Reads what write_csv() wrote (header and rows, every value finite)
/// back into trace: exactly the traced numbers (valve_code is not in the
/// CSV and reads as 0). False with a one-line reason (naming the line) in why.
bool read_csv(std::istream& in, Trace& trace, std::string& why);

/// FNV-1a 64 over the IEEE-754 double bits of the applied voltages u_v: any numeric
/// change in the loop changes it.
std::uint64_t command_hash(const Trace& trace);

}  // namespace aquaservo::plant_sim
