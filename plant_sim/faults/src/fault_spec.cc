#include "aquaservo/plant_sim/fault_spec.h"

#include <charconv>
#include <cmath>

#include "aquaservo/core/gains.h"

namespace aquaservo::plant_sim {

namespace {

struct KindInfo {
  FaultKind kind;
  std::string_view name;
  double param;
  ParamRange range;
};

constexpr std::array<KindInfo, kFaultKindCount> kKinds{{
    {FaultKind::kOpenWire, "open-wire", 0.0, {0.0, 0.0, ""}},
    {FaultKind::kStuck, "stuck", 0.0, {0.0, 0.0, ""}},
    {FaultKind::kOffset, "offset", 0.001, {-0.1, 0.1, "m"}},
    {FaultKind::kNoiseBurst, "noise-burst", 0.0005, {1e-6, 0.01, "m"}},
    {FaultKind::kValveStuck, "valve-stuck", 0.0, {0.0, 0.0, ""}},
    {FaultKind::kValveSign, "valve-sign", 0.0, {0.0, 0.0, ""}},
    {FaultKind::kLoadJam, "load-jam", 0.0, {0.0, 0.0, ""}},
    {FaultKind::kOverrun, "overrun", 0.0015, {0.0011, 0.1, "s"}},
    {FaultKind::kLinkLoss, "link-loss", 0.0, {0.0, 0.0, ""}},
}};

const KindInfo& info(FaultKind k) { return kKinds[static_cast<std::size_t>(k)]; }

bool parse_double(std::string_view s, double& out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

}  // namespace

std::string_view fault_name(FaultKind k) { return info(k).name; }

std::optional<FaultKind> fault_kind(std::string_view name) {
  for (const KindInfo& i : kKinds)
    if (i.name == name) return i.kind;
  return std::nullopt;
}

double default_param(FaultKind k) { return info(k).param; }

ParamRange param_range(FaultKind k) { return info(k).range; }

std::int64_t FaultSpec::tick() const {
  return static_cast<std::int64_t>(std::ceil(t_s / core::kControlPeriodS - 1e-9));
}

std::optional<FaultSpec> parse_fault(std::string_view text, double max_t_s, std::string& error) {
  const std::size_t at = text.find('@');
  std::string kinds;
  for (const KindInfo& i : kKinds) kinds += (kinds.empty() ? "" : ", ") + std::string(i.name);
  if (at == std::string_view::npos) {
    error = "--fault: expected KIND@T_S[:PARAM], KIND one of " + kinds;
    return std::nullopt;
  }
  const auto kind = fault_kind(text.substr(0, at));
  if (!kind) {
    error = "--fault: unknown kind '" + std::string(text.substr(0, at)) + "', expected one of " + kinds;
    return std::nullopt;
  }
  std::string_view rest = text.substr(at + 1);
  const std::size_t colon = rest.find(':');
  FaultSpec f{*kind, 0.0, default_param(*kind)};
  if (!parse_double(rest.substr(0, colon), f.t_s) || f.t_s < 0.0 || f.t_s > max_t_s) {
    error = "--fault: time T_S must be a number of seconds in [0, " + std::to_string(max_t_s) + "]";
    return std::nullopt;
  }
  if (colon != std::string_view::npos) {
    const ParamRange r = param_range(*kind);
    if (r.unit[0] == '\0') {
      error = "--fault: " + std::string(info(*kind).name) + " takes no PARAM";
      return std::nullopt;
    }
    if (!parse_double(rest.substr(colon + 1), f.param) || f.param < r.lo || f.param > r.hi) {
      error = "--fault: " + std::string(info(*kind).name) + " PARAM must be in [" +
              std::to_string(r.lo) + ", " + std::to_string(r.hi) + "] " + r.unit;
      return std::nullopt;
    }
  }
  return f;
}

}  // namespace aquaservo::plant_sim
