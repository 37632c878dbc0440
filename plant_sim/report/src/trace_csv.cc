// The trace CSV: written with the columns a run has, read back by column
// name so that every tool reads what every other writes (issue 17).
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::plant_sim {

namespace {

// Appends the shortest text that reads back as exactly v (std::to_chars).
// A firmware value (a float widened to double) is written as the shortest
// text of the float: "0.28", not "0.2800000011920929"; read back as float
// and widened it is the same double again.
char* put(char* at, char* end, double v, bool firmware_float) {
  const auto r = firmware_float ? std::to_chars(at, end, static_cast<float>(v))
                                : std::to_chars(at, end, v);
  return r.ptr;
}

char* put_int(char* at, char* end, unsigned v) { return std::to_chars(at, end, v).ptr; }

// The fields of a row, in CsvColumn order (the integers as doubles).
void row_values(const TraceRow& w, double (&v)[kCsvColumnCount]) {
  const double all[kCsvColumnCount] = {w.t_s,   w.r_m,   w.y_m,   w.x[0],   w.x[1],
                                       w.x[2],  w.xh[0], w.xh[1], w.xh[2],  w.u_v,
                                       w.r_v,   w.r_a,   static_cast<double>(w.state),
                                       static_cast<double>(w.status_word),
                                       static_cast<double>(w.fault_taken)};
  std::memcpy(v, all, sizeof v);
}

void store(TraceRow& w, int c, double v) {
  switch (c) {
    case kColT: w.t_s = v; break;
    case kColR: w.r_m = v; break;
    case kColY: w.y_m = v; break;
    case kColX1: case kColX2: case kColX3: w.x[c - kColX1] = v; break;
    case kColXh1: case kColXh2: case kColXh3: w.xh[c - kColXh1] = v; break;
    case kColU: w.u_v = v; break;
    case kColRv: w.r_v = v; break;
    case kColRa: w.r_a = v; break;
    case kColState: w.state = static_cast<std::uint8_t>(v); break;
    case kColStatus: w.status_word = static_cast<std::uint16_t>(v); break;
    case kColFault: w.fault_taken = static_cast<std::uint8_t>(v); break;
    default: break;
  }
}

bool integer_column(int c) { return c >= kColState; }

// Largest value each integer column holds (its field's type).
double integer_max(int c) { return c == kColStatus ? 65535.0 : 255.0; }

// Splits a line at commas (no quoting: the trace CSV holds numbers and names only).
std::vector<std::string_view> fields(const std::string& line) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    out.emplace_back(line.data() + from, (comma == std::string::npos ? line.size() : comma) - from);
    if (comma == std::string::npos) return out;
    from = comma + 1;
  }
}

// Parses one field of column c (-1: an unknown column, any finite number);
// false when it is not a whole finite number of the column's type.
bool parse(std::string_view f, int c, double& v) {
  const char* b = f.data();
  const char* e = f.data() + f.size();
  std::from_chars_result r{};
  if (c >= 0 && integer_column(c)) {
    unsigned n = 0;
    r = std::from_chars(b, e, n);
    v = static_cast<double>(n);
    return r.ec == std::errc{} && r.ptr == e && b != e && v <= integer_max(c);
  }
  if (c >= 0 && kCsvFloatColumn[c]) {
    float x = 0;
    r = std::from_chars(b, e, x);
    v = static_cast<double>(x);
  } else {
    r = std::from_chars(b, e, v);
  }
  return r.ec == std::errc{} && r.ptr == e && b != e && std::isfinite(v);
}

}  // namespace

void write_csv(std::ostream& out, const Trace& trace) {
  bool on[kCsvColumnCount];
  for (int c = 0; c < kCsvColumnCount; ++c)
    on[c] = c < kColRv || (c <= kColRa ? trace.reference_rates : trace.supervised);
  std::string header;
  for (int c = 0; c < kCsvColumnCount; ++c)
    if (on[c]) header += std::string(header.empty() ? "" : ",") + kCsvColumnName[c];
  out << header << '\n';
  char line[kCsvColumnCount * 26 + 2];
  for (const TraceRow& w : trace.rows) {
    double v[kCsvColumnCount];
    row_values(w, v);
    char* at = line;
    for (int c = 0; c < kCsvColumnCount; ++c) {
      if (!on[c]) continue;
      if (at != line) *at++ = ',';
      at = integer_column(c) ? put_int(at, line + sizeof line, static_cast<unsigned>(v[c]))
                             : put(at, line + sizeof line, v[c], kCsvFloatColumn[c]);
    }
    *at++ = '\n';
    out.write(line, at - line);
  }
}

bool read_csv(std::istream& in, Trace& trace, std::string& why, std::initializer_list<CsvColumn> required) {
  trace.rows.clear();
  trace.columns = 0;
  std::string line;
  if (!std::getline(in, line)) {
    why = "empty file (expected a header line naming the columns, e.g. t,r,y,...,u)";
    return false;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  // Header: each field's column, -1 for a name this reader does not know.
  std::vector<int> column;
  for (std::string_view name : fields(line)) {
    int c = -1;
    for (int k = 0; k < kCsvColumnCount; ++k)
      if (name == kCsvColumnName[k]) c = k;
    if (c >= 0 && trace.has(c)) {
      why = "line 1: column '" + std::string(name) + "' appears twice in the header";
      return false;
    }
    if (c >= 0) trace.columns |= 1u << c;
    column.push_back(c);
  }
  for (CsvColumn c : required)
    if (!trace.has(c)) {
      why = "line 1: no column '" + std::string(kCsvColumnName[c]) + "' in the header (this command needs it)";
      return false;
    }
  for (long n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string_view> f = fields(line);
    if (f.size() != column.size()) {
      why = "line " + std::to_string(n) + ": " + std::to_string(f.size()) + " fields, the header names " +
            std::to_string(column.size());
      return false;
    }
    TraceRow row{};
    for (int c = 0; c < kCsvColumnCount; ++c)
      if (!integer_column(c) && !trace.has(c)) store(row, c, NAN);
    for (std::size_t i = 0; i < f.size(); ++i) {
      double v = 0.0;
      if (!parse(f[i], column[i], v)) {
        why = "line " + std::to_string(n) + ", column " + std::to_string(i + 1) + ": '" + std::string(f[i]) +
              "' is not " + (column[i] >= 0 && integer_column(column[i]) ? "an integer in range" : "a finite number");
        return false;
      }
      store(row, column[i], v);
    }
    trace.rows.push_back(row);
  }
  if (trace.rows.empty()) {
    why = "no data rows after the header";
    return false;
  }
  trace.reference_rates = trace.has(kColRv) && trace.has(kColRa);
  trace.supervised = trace.has(kColState);
  return true;
}

}  // namespace aquaservo::plant_sim
