// One CSV schema, read by name (issue 17, docs/design.md "The CSV schema"):
// - the CSV of every kind of trace the tools write (a scenario, a profiled
//   move with a re-target, a sine, a recorded trajectory, a supervised run
//   with a fault, the identification experiment, a board's trace download
//   through capture_trace) names the columns it has, and read back by name
//   gives every column bit-exactly (doubles as doubles, firmware floats as
//   floats, the supervisor's integers as integers);
// - the readers' requirements hold on each: plot (t and x1 or y), identify
//   (t, y, u) on the experiments;
// - columns in another order and unknown columns (a later tool's) are read
//   by name; a missing required column, a duplicate, a short row, a
//   non-finite or out-of-range value are refused with one line naming it;
// - t of tick k is the double nearest k / 1000 ("0.478", not 0.47800000000000004).
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include "aquaservo/hal/converters.h"
#include "aquaservo/plant_sim/fault_spec.h"
#include "aquaservo/plant_sim/identify_run.h"
#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/plant_sim/telemetry_client.h"
#include "aquaservo/plant_sim/trace.h"
#include "check.h"

namespace ps = aquaservo::plant_sim;

namespace {

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string csv_of(const ps::Trace& t) {
  std::ostringstream o;
  ps::write_csv(o, t);
  return o.str();
}

std::string header_of(const std::string& csv) { return csv.substr(0, csv.find('\n')); }

// Written, read back by name: the same header and every written column
// bit-exact, on every row.
void round_trip(const char* what, const ps::Trace& t, const std::string& want_header, bool experiment) {
  const std::string csv = csv_of(t);
  CHECK(header_of(csv) == want_header);
  if (header_of(csv) != want_header) std::fprintf(stderr, "%s: header %s\n", what, header_of(csv).c_str());
  ps::Trace back;
  std::string why;
  std::istringstream in(csv);
  CHECK(ps::read_csv(in, back, why, {ps::kColT}));  // plot's needs: t ...
  CHECK(back.has(ps::kColX1) || back.has(ps::kColY));  // ... and a position
  std::istringstream in2(csv);
  ps::Trace fit;
  const bool identify_ok = ps::read_csv(in2, fit, why, {ps::kColT, ps::kColY, ps::kColU});
  CHECK(identify_ok || !experiment);
  CHECK(back.rows.size() == t.rows.size());
  CHECK(back.reference_rates == t.reference_rates && back.supervised == t.supervised);
  std::size_t bad = 0;
  for (std::size_t k = 0; k < t.rows.size() && k < back.rows.size(); ++k) {
    const ps::TraceRow& a = t.rows[k];
    const ps::TraceRow& b = back.rows[k];
    bool ok = same(a.t_s, b.t_s) && same(a.r_m, b.r_m) && same(a.y_m, b.y_m) && same(a.u_v, b.u_v);
    for (int i = 0; i < 3; ++i) ok = ok && same(a.x[i], b.x[i]) && same(a.xh[i], b.xh[i]);
    if (t.reference_rates) ok = ok && same(a.r_v, b.r_v) && same(a.r_a, b.r_a);
    if (t.supervised) ok = ok && a.state == b.state && a.status_word == b.status_word && a.fault_taken == b.fault_taken;
    if (!ok) ++bad;
  }
  CHECK(bad == 0);
  if (bad) std::fprintf(stderr, "%s: %zu rows differ\n", what, bad);
}

const std::string kBase = "t,r,y,x1,x2,x3,xh1,xh2,xh3,u";

void every_writer() {
  ps::RunSpec scenario;
  scenario.ticks = 600;
  const ps::Trace s = ps::run_sil(scenario);
  round_trip("scenario", s, kBase, false);
  // Tick 478's time is the decimal 0.478 (k / 1000, not k x 1e-3).
  CHECK(s.rows[478].t_s == 0.478 && csv_of(s).find("\n0.478,") != std::string::npos);

  ps::RunSpec move;
  move.ticks = 800;
  move.setpoint.kind = ps::SetpointKind::kMove;
  move.setpoint.start_m = 0.25;
  move.setpoint.target_m = 0.30;
  move.setpoint.moves.push_back({400, 0.27f});
  round_trip("move + re-target", ps::run_sil(move), kBase + ",rv,ra", false);

  ps::RunSpec sine = move;
  sine.setpoint.kind = ps::SetpointKind::kSine;
  sine.setpoint.moves.clear();
  round_trip("sine", ps::run_sil(sine), kBase + ",rv,ra", false);

  ps::RunSpec traj = sine;
  traj.setpoint.kind = ps::SetpointKind::kTrajectory;
  traj.setpoint.trajectory = {{0.0, 0.25}, {0.2, 0.3}, {0.6, 0.28}};
  round_trip("trajectory", ps::run_sil(traj), kBase + ",rv,ra", false);

  ps::RunSpec fault;
  fault.ticks = 300;
  fault.supervised = true;
  std::string err;
  const auto f = ps::parse_fault("valve-stuck@0.02", 0.3, err);
  CHECK(f.has_value());
  if (f) fault.faults.push_back(*f);
  const ps::Trace ft = ps::run_sil(fault);
  round_trip("supervised with a fault", ft, kBase + ",state,status,fault", false);
  // The supervisor's columns say what it did: a fault taken once, a fault state after.
  int taken = 0;
  for (const ps::TraceRow& r : ft.rows) taken += r.fault_taken != 0;
  CHECK(taken == 1 && (ft.rows.back().state & 0b1000u) == 0);

  ps::IdentRunSpec ident;
  ident.ident.duration_ticks = 1500;
  round_trip("identify-run", ps::run_identification(ident), kBase, true);

  // The board's trace download: capture_trace() of the records, as
  // `aquasim board trace-download` writes it.
  ps::TraceCapture cap;
  for (std::size_t k = 0; k < ft.rows.size(); ++k) {
    aquaservo::trace::TraceSample r;
    r.tick = static_cast<std::uint32_t>(1000 + k);
    r.position_m = static_cast<float>(ft.rows[k].y_m);
    r.setpoint_m = static_cast<float>(ft.rows[k].r_m);
    r.valve_code = ft.rows[k].valve_code;
    for (int i = 0; i < 3; ++i) r.estimate[i] = static_cast<float>(ft.rows[k].xh[i]);
    r.status_word = ft.rows[k].status_word;
    r.fault_taken = ft.rows[k].fault_taken;
    r.flags = aquaservo::trace::kFlagEnabled;
    cap.records.push_back(r);
  }
  const ps::Trace board = ps::capture_trace(cap, aquaservo::hal::kIdealDac);
  round_trip("board trace-download", board, kBase + ",state,status,fault", true);
  CHECK(board.rows.size() == 301 && board.rows[278].t_s == 1.278);
}

bool read(const std::string& csv, ps::Trace& t, std::string& why, std::initializer_list<ps::CsvColumn> need) {
  std::istringstream in(csv);
  why.clear();
  return ps::read_csv(in, t, why, need);
}

void by_name() {
  ps::Trace t;
  std::string why;
  // Another order, an unknown column, CRLF line ends: read by name.
  CHECK(read("scope_ch1,u,t,y\r\n7,1.5,0,0.25\r\n8,-2,0.001,0.2500001\r\n", t, why, {ps::kColT, ps::kColY, ps::kColU}));
  CHECK(t.rows.size() == 2 && t.rows[1].t_s == 0.001 && t.rows[1].u_v == -2.0 &&
        t.rows[1].y_m == static_cast<double>(0.2500001f));
  CHECK(t.has(ps::kColU) && !t.has(ps::kColX1) && std::isnan(t.rows[0].x[0]) && !t.supervised);
  // A missing required column: named.
  CHECK(!read("t,y\n0,0.25\n", t, why, {ps::kColT, ps::kColY, ps::kColU}));
  CHECK(why == "line 1: no column 'u' in the header (this command needs it)");
  CHECK(!read("settling(2%)=0.1 s\n", t, why, {ps::kColT}));
  CHECK(why.find("no column 't'") != std::string::npos);
  CHECK(!read("t,u,u\n0,1,1\n", t, why, {ps::kColT}));
  CHECK(why == "line 1: column 'u' appears twice in the header");
  CHECK(!read("t,u\n0,1\n0.001\n", t, why, {ps::kColT}));
  CHECK(why == "line 3: 1 fields, the header names 2");
  CHECK(!read("t,u\n0,nan\n", t, why, {ps::kColT}));
  CHECK(why == "line 2, column 2: 'nan' is not a finite number");
  CHECK(!read("t,extra\n0,\n", t, why, {ps::kColT}));  // an unknown column still holds a number
  CHECK(why == "line 2, column 2: '' is not a finite number");
  CHECK(!read("t,state\n0,256\n", t, why, {ps::kColT}));
  CHECK(why == "line 2, column 2: '256' is not an integer in range");
  CHECK(!read("t,u\n", t, why, {ps::kColT}));
  CHECK(why == "no data rows after the header");
}

}  // namespace

int main() {
  every_writer();
  by_name();
  return aquaservo::test::finish("test_csv_schema");
}
