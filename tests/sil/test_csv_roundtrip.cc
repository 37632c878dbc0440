// The CSV of a run reads back as exactly the traced numbers: every double
// column parsed as double, every firmware (float) column parsed as float and
// widened, is bit-identical to the trace; and the text is the shortest form
// (the setpoint 0.28f is "0.28", t = 3 ms is "0.003").
#include <charconv>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/sil_run.h"
#include "aquaservo/plant_sim/trace.h"
#include "check.h"

namespace ps = aquaservo::plant_sim;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void round_trip(const ps::RunSpec& spec) {
  const ps::Trace trace = ps::run_sil(spec);
  std::ostringstream out;
  ps::write_csv(out, trace);
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  CHECK(line == "t,r,y,x1,x2,x3,xh1,xh2,xh3,u");
  std::size_t row = 0, mismatches = 0, longest = 0;
  while (std::getline(in, line)) {
    CHECK(row < trace.rows.size());
    if (row >= trace.rows.size()) break;
    const ps::TraceRow& w = trace.rows[row];
    const double want[10] = {w.t_s, w.r_m, w.y_m, w.x[0], w.x[1], w.x[2], w.xh[0], w.xh[1], w.xh[2], w.u_v};
    const char* at = line.data();
    const char* end = line.data() + line.size();
    for (int c = 0; c < 10; ++c) {
      const char* field_end = static_cast<const char*>(std::memchr(at, ',', static_cast<std::size_t>(end - at)));
      if (field_end == nullptr) field_end = end;
      longest = std::max(longest, static_cast<std::size_t>(field_end - at));
      double got = 0;
      if (ps::kCsvFloatColumn[c]) {
        float f = 0;
        const auto r = std::from_chars(at, field_end, f);
        CHECK(r.ptr == field_end);
        got = static_cast<double>(f);
      } else {
        const auto r = std::from_chars(at, field_end, got);
        CHECK(r.ptr == field_end);
      }
      if (!same_bits(got, want[c])) ++mismatches;
      at = field_end + (field_end == end ? 0 : 1);
    }
    ++row;
  }
  CHECK(row == trace.rows.size());
  CHECK(mismatches == 0);
  CHECK(longest <= 24);  // "-1.2345678901234567e-100" is the widest a double needs
  // Shortest forms where they are known.
  CHECK(out.str().find("\n0.003,0.28,") != std::string::npos);
}

}  // namespace

int main() {
  ps::RunSpec ideal;
  round_trip(ideal);
  ps::RunSpec quantised;  // 12-bit converters, noise: float values off the decimal grid
  quantised.scenario = ps::Scenario::kLong;
  quantised.converters.adc_bits = 12;
  quantised.converters.dac_bits = 12;
  quantised.converters.noise_std_m = 1e-5;
  quantised.converters.seed = 3;
  round_trip(quantised);
  return aquaservo::test::finish("test_csv_roundtrip");
}
