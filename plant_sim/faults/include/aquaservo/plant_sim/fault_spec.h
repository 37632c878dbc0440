// A fault to inject into a simulated run: what, when, how much. Parsed from
// `--fault KIND@T_S[:PARAM]`; the same spec drives the host run and the
// plant side of a processor-in-the-loop run.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace aquaservo::plant_sim {

/// The injectable faults.
enum class FaultKind : std::uint8_t {
  kOpenWire,    ///< 4-20 mA loop current to 0: the code a 0 mA input reads
  kStuck,       ///< sensor freezes at its last code
  kOffset,      ///< sensor jumps by PARAM metres (default 1 mm)
  kNoiseBurst,  ///< Gaussian noise of PARAM metres std dev (default 0.5 mm) for 50 ms
  kValveStuck,  ///< DAC output freezes at its last code; the enable still works
  kValveSign,   ///< valve reversed: the card applies -u
  kLoadJam,     ///< piston blocked where it is
  kOverrun,     ///< one tick's compute takes PARAM seconds (default 1.5 ms)
  kLinkLoss,    ///< the master goes silent: no command, no heartbeat
};

/// Number of kinds.
inline constexpr std::size_t kFaultKindCount = 9;

/// Every kind, in the order the campaign reports them.
inline constexpr std::array<FaultKind, kFaultKindCount> kAllFaultKinds{
    FaultKind::kOpenWire,   FaultKind::kStuck,     FaultKind::kOffset,
    FaultKind::kNoiseBurst, FaultKind::kValveStuck, FaultKind::kValveSign,
    FaultKind::kLoadJam,    FaultKind::kOverrun,   FaultKind::kLinkLoss};

/// Command-line name of a kind ("open-wire", ...).
std::string_view fault_name(FaultKind k);

/// Kind for a command-line name; nullopt if unknown.
std::optional<FaultKind> fault_kind(std::string_view name);

/// Default PARAM of a kind (0 where it takes none).
double default_param(FaultKind k);

/// Accepted PARAM range of a kind, for validation and the error line.
struct ParamRange {
  double lo;            ///< lowest accepted
  double hi;            ///< highest accepted
  const char* unit;     ///< "m", "s" or "" (no parameter)
};
/// The range for kind k (lo = hi = 0 where it takes no parameter).
ParamRange param_range(FaultKind k);

/// One injection.
struct FaultSpec {
  FaultKind kind = FaultKind::kOpenWire;
  double t_s = 0.0;    ///< injection time, seconds from the run's start (>= 0)
  double param = 0.0;  ///< kind's parameter (default_param if not given)
  /// First tick at which the fault acts: ceil(t_s / Ts).
  std::int64_t tick() const;
};

/// Parses "KIND@T_S[:PARAM]". On failure returns nullopt and sets error to
/// one line naming the accepted kinds or the range that was violated.
std::optional<FaultSpec> parse_fault(std::string_view text, double max_t_s, std::string& error);

}  // namespace aquaservo::plant_sim
