#include "report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <sys/utsname.h>
#include <unistd.h>

namespace aquaservo::aquabench {
namespace {

double nearest_rank(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size());
  std::size_t rank = static_cast<std::size_t>(std::ceil(pos));
  if (rank < 1) rank = 1;
  if (rank > sorted.size()) rank = sorted.size();
  return sorted[rank - 1];
}

// The two histogram layouts keep their extremes as fields and as
// accessors respectively; the summary itself is one.
struct Extremes {
  std::uint32_t count, min, max;
};

template <class Histogram>
Percentiles scaled_percentiles(const Histogram& h, const Extremes& e, double ns_per_unit) {
  const double k = ns_per_unit / 1000.0;
  if (e.count == 0) return {0, 0, 0, 0, 0};
  return {e.min * k, h.quantile(0.5) * k, h.quantile(0.99) * k, h.quantile(0.999) * k,
          e.max * k};
}

}  // namespace

Spread spread_of(std::vector<double> samples) {
  std::sort(samples.begin(), samples.end());
  return {nearest_rank(samples, 0.5), nearest_rank(samples, 0.1), nearest_rank(samples, 0.9)};
}

Percentiles percentiles_us(const timing::HistogramData<>& h, double ns_per_unit) {
  return scaled_percentiles(h, {h.count, h.min, h.max}, ns_per_unit);
}

Percentiles percentiles_us(const timing::DeviationHistogramData<>& h, double ns_per_unit) {
  return scaled_percentiles(h, {h.count(), h.min(), h.max()}, ns_per_unit);
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string json_percentiles(const Percentiles& p) {
  return "{\"min\": " + json_number(p.min) + ", \"p50\": " + json_number(p.p50) +
         ", \"p99\": " + json_number(p.p99) + ", \"p999\": " + json_number(p.p999) +
         ", \"max\": " + json_number(p.max) + "}";
}

std::string json_spread(const Spread& s) {
  return "{\"median\": " + json_number(s.median) + ", \"p10\": " + json_number(s.p10) +
         ", \"p90\": " + json_number(s.p90) + "}";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

Machine this_machine() {
  Machine m{"unknown", static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)), "unknown"};
  std::ifstream info("/proc/cpuinfo");
  std::string line;
  while (std::getline(info, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos && colon + 2 <= line.size()) m.cpu = line.substr(colon + 2);
      break;
    }
  }
  utsname u{};
  if (uname(&u) == 0) m.kernel = u.release;
  return m;
}

std::string json_machine(const Machine& m) {
  return "{\"cpu\": " + json_string(m.cpu) + ", \"cpus\": " + std::to_string(m.cpus) +
         ", \"kernel\": " + json_string(m.kernel) + "}";
}

std::string describe(const Machine& m) {
  return m.cpu + ", " + std::to_string(m.cpus) + " CPUs, kernel " + m.kernel;
}

}  // namespace aquaservo::aquabench
