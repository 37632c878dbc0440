#include "aquaservo/plant_sim/ident_trace.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace aquaservo::plant_sim {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

bool number(const std::string& text, double& v) {
  if (text.empty()) return false;
  char* end = nullptr;
  v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(v);
}

}  // namespace

bool read_ident_csv(std::istream& in, IdentData& out, std::string& error) {
  out = IdentData{};
  std::string line;
  if (!std::getline(in, line)) {
    error = "empty file (expected the header t,r,y,...,u)";
    return false;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> head = split(line);
  int ct = -1, cy = -1, cu = -1;
  for (int i = 0; i < static_cast<int>(head.size()); ++i) {
    if (head[i] == "t") ct = i;
    if (head[i] == "y") cy = i;
    if (head[i] == "u") cu = i;
  }
  if (ct < 0 || cy < 0 || cu < 0) {
    error = "line 1: header lacks a t, y or u column (expected t,r,y,x1,x2,x3,xh1,xh2,xh3,u)";
    return false;
  }
  double t_prev = 0.0;
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    double t = 0, y = 0, u = 0;
    if (cells.size() != head.size() || !number(cells[ct], t) || !number(cells[cy], y) ||
        !number(cells[cu], u)) {
      error = "line " + std::to_string(n) + ": expected " + std::to_string(head.size()) +
              " numeric cells";
      return false;
    }
    const std::size_t k = out.y_m.size();
    if (k == 1) out.ts_s = t - t_prev;
    if (k >= 1) {
      const double step = t - t_prev;
      if (!(out.ts_s > 0.0) || std::fabs(step - out.ts_s) > 1e-9 * std::fmax(1.0, std::fabs(t))) {
        error = "line " + std::to_string(n) + ": time step differs from the first (rows must be one tick apart)";
        return false;
      }
    }
    t_prev = t;
    out.y_m.push_back(y);
    out.u_v.push_back(u);
  }
  return true;
}

}  // namespace aquaservo::plant_sim
