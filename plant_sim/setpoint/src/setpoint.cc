#include "aquaservo/plant_sim/setpoint.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/input_file.h"

namespace aquaservo::plant_sim {
namespace {

constexpr double kTwoPi = 6.283185307179586;

core::Reference<float> sine(const SetpointSpec& s, double t_s) {
  const double w = kTwoPi * s.sine_freq_hz, a = s.sine_amplitude_m;
  const double sn = std::sin(w * t_s), cs = std::cos(w * t_s);
  return {static_cast<float>(s.start_m + a * sn), static_cast<float>(a * w * cs),
          static_cast<float>(-a * w * w * sn), static_cast<float>(-a * w * w * w * cs)};
}

core::Reference<float> piecewise_linear(const std::vector<TrajectoryPoint>& p, double t_s) {
  if (p.empty()) return {};
  if (t_s <= p.front().t_s) return {static_cast<float>(p.front().r_m), 0.0f, 0.0f, 0.0f};
  if (t_s >= p.back().t_s) return {static_cast<float>(p.back().r_m), 0.0f, 0.0f, 0.0f};
  // Binary search for the row interval holding t_s.
  std::size_t lo = 0, hi = p.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (p[mid].t_s <= t_s ? lo : hi) = mid;
  }
  const double slope = (p[hi].r_m - p[lo].r_m) / (p[hi].t_s - p[lo].t_s);
  return {static_cast<float>(p[lo].r_m + slope * (t_s - p[lo].t_s)), static_cast<float>(slope),
          0.0f, 0.0f};
}

// Parses one decimal number filling the whole of [b, e); false otherwise.
bool number(const std::string& text, double& out) {
  const char* b = text.c_str();
  while (*b == ' ' || *b == '\t') ++b;
  if (*b == '\0') return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(b, &end);
  while (*end == ' ' || *end == '\t' || *end == '\r') ++end;
  return *end == '\0' && errno != ERANGE;
}

}  // namespace

core::Reference<float> streamed_reference(const SetpointSpec& s, double t_s) {
  if (s.kind == SetpointKind::kSine) return sine(s, t_s);
  return piecewise_linear(s.trajectory, t_s);
}

bool load_trajectory(const std::string& path, double lo_m, double hi_m,
                     std::vector<TrajectoryPoint>& points, std::string& err) {
  std::string text;
  if (!read_text_file(path, text, err)) return false;
  std::istringstream in(text);
  std::vector<TrajectoryPoint> out;
  std::string line;
  // Without a header: rows "t_s,r_m". With one (a first line that is not
  // numbers): the columns named t (or t_s) and r (or r_m), in any order
  // among others, so a run's CSV replays its reference.
  std::size_t fields = 2, t_col = 0, r_col = 1;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string where = path + ":" + std::to_string(n) + ": ";
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> f(1);
    for (char c : line) {
      if (c == ',') f.emplace_back();
      else f.back().push_back(c);
    }
    double probe = 0.0;
    if (n == 1 && !number(f[0], probe)) {
      t_col = r_col = f.size();
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (f[i] == "t" || f[i] == "t_s") t_col = i;
        if (f[i] == "r" || f[i] == "r_m") r_col = i;
      }
      if (t_col == f.size() || r_col == f.size()) {
        err = where + "no column '" + (t_col == f.size() ? "t" : "r") + "' in the header (t_s,r_m rows, or a run CSV)";
        return false;
      }
      fields = f.size();
      continue;
    }
    if (f.size() != fields) {
      err = where + std::to_string(f.size()) + " values, expected " +
            (fields == 2 ? std::string("two \"t_s,r_m\"") : std::to_string(fields) + " (the header's)");
      return false;
    }
    TrajectoryPoint p{};
    if (!number(f[t_col], p.t_s) || !number(f[r_col], p.r_m) || !std::isfinite(p.t_s) || !std::isfinite(p.r_m)) {
      err = where + "t or r is not a finite number";
      return false;
    }
    if (p.t_s < 0.0 || (!out.empty() && !(p.t_s > out.back().t_s))) {
      err = where + "time must be >= 0 and strictly increasing";
      return false;
    }
    if (!(p.r_m >= lo_m && p.r_m <= hi_m)) {
      err = where + "r outside the stroke [" + std::to_string(lo_m).substr(0, 4) + ", " +
            std::to_string(hi_m).substr(0, 4) + "] m";
      return false;
    }
    out.push_back(p);
  }
  if (out.empty()) {
    err = path + ": no rows";
    return false;
  }
  points = std::move(out);
  return true;
}

}  // namespace aquaservo::plant_sim
