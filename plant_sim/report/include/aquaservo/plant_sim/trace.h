// A run's per-tick record, its summary figures and its CSV form.
#pragma once

#include <cstdint>
#include <initializer_list>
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
  // Supervised runs only (0 otherwise); the CSV's state, status, fault columns.
  std::uint8_t state;        ///< supervisor::DeviceState after the tick
  std::uint16_t status_word; ///< supervisor status word
  std::uint8_t fault_taken;  ///< supervisor::FaultCode that entered FAULT_REACTION, 0 if none
};

/// Rows k = 0..N of one run.
struct Trace {
  std::vector<TraceRow> rows;
  bool reference_rates = false;  ///< a moving reference: the CSV adds rv, ra
  bool supervised = false;       ///< the device state machine ran: the CSV adds state, status, fault
  /// read_csv(): bit c set when column c (CsvColumn) was in the file; the
  /// fields of an absent column read as NaN (integers as 0).
  std::uint32_t columns = 0;
  /// True when read_csv() found column c.
  bool has(int c) const { return (columns >> c & 1u) != 0; }
};

/// Time of tick k of the 1 kHz loop: k / 1000, the double nearest the
/// decimal (k x 1e-3 is not: 478 x 1e-3 = 0.47800000000000004).
inline double tick_time_s(std::int64_t k) { return static_cast<double>(k) / 1000.0; }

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

/// The columns of the run CSV, in the order write_csv() writes them: t, r,
/// y, x1..x3, xh1..xh3, u always; rv, ra with reference rates; state,
/// status, fault for a supervised run. docs/design.md, "The CSV schema".
enum CsvColumn : int {
  kColT, kColR, kColY, kColX1, kColX2, kColX3, kColXh1, kColXh2, kColXh3, kColU,
  kColRv, kColRa, kColState, kColStatus, kColFault, kCsvColumnCount
};

/// Header name of each CsvColumn.
inline constexpr const char* kCsvColumnName[kCsvColumnCount] = {
    "t", "r", "y", "x1", "x2", "x3", "xh1", "xh2", "xh3", "u", "rv", "ra", "state", "status", "fault"};

/// Columns that hold firmware values (floats, widened): r, y, xh1..xh3,
/// rv, ra. t, x1..x3 and u are host doubles; state, status, fault integers.
inline constexpr bool kCsvFloatColumn[kCsvColumnCount] = {
    false, true, true, false, false, false, true, true, true, false, true, true, false, false, false};

/// Writes the header (the columns trace.reference_rates and
/// trace.supervised call for) and one row per tick, each value as the
/// shortest text that round-trips (std::to_chars): a double column read as
/// double, a firmware column (kCsvFloatColumn) read as float, gives back
/// exactly the traced value.
void write_csv(std::ostream& out, const Trace& trace);

/// Reads a trace CSV by column name: the header names the columns, in any
/// order; a known name (kCsvColumnName) fills its field, any other column
/// is skipped (a later tool's additions), and each row must have one
/// finite number per header field. Every column in `required` must be in
/// the header. Exactly the traced numbers come back (valve_code is not in
/// the CSV and reads as 0). False with a one-line reason in why: the
/// missing column by name, or the line and column of a bad value.
bool read_csv(std::istream& in, Trace& trace, std::string& why,
              std::initializer_list<CsvColumn> required = {kColT});

/// FNV-1a 64 over the IEEE-754 double bits of the applied voltages u_v: any numeric
/// change in the loop changes it.
std::uint64_t command_hash(const Trace& trace);

}  // namespace aquaservo::plant_sim
