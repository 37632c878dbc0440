// The null-offset measurement: while the closed loop holds the axis at
// rest in ACTIVE, the mean of the command the loop gives the valve (before
// the wiring sign, with the null offset it already applies) is the command
// that holds the axis at rest: the valve's null offset, to be stored as
// valve.null_offset_v. After that the controller's own command at rest is
// about 0 V and the position error the offset caused (offset / Kp with
// the paper's proportional law) is gone. The position's drift over the
// measurement says whether the axis really was at rest (it is reported,
// and a drift beyond kMaxDriftM marks the result unusable).
// Pure, constexpr, O(1) per tick; no libm.
#pragma once

#include <cstdint>

namespace aquaservo::technician {

/// Accepted measurement lengths.
struct NullOffsetRanges {
  static constexpr std::uint32_t kMinTicks = 200;    ///< 0.2 s at 1 kHz: a few hold-loop time constants
  static constexpr std::uint32_t kMaxTicks = 10000;  ///< 10 s
  /// Largest drift of the position over the measurement for a usable
  /// result, metres: 0.1 mm, far above the drift of a held axis (noise
  /// only) and far below that of a move.
  static constexpr float kMaxDriftM = 1.0e-4f;
};

/// Why a start was refused (the link's detail byte).
enum class NullOffsetError : std::uint8_t {
  kOk = 0,
  kTicks = 1,   ///< length outside [200, 10000] ticks
  kMoving = 2,  ///< a profiled move is running
};

/// The reason as a phrase (for the host's error line). Pure.
constexpr const char* describe(NullOffsetError e) {
  switch (e) {
    case NullOffsetError::kOk: return "ok";
    case NullOffsetError::kTicks: return "length outside [200, 10000] ticks (0.2 to 10 s)";
    case NullOffsetError::kMoving: return "the axis is moving: wait until it is at rest";
  }
  return "unknown reason";
}

/// What a measurement found.
struct NullOffsetResult {
  std::uint32_t ticks = 0;   ///< ticks measured so far
  float mean_v = 0.0f;       ///< mean valve command (before the sign), volts
  float drift_m = 0.0f;      ///< last minus first position, metres
  bool done = false;         ///< all ticks measured
  bool at_rest = false;      ///< done and |drift| <= kMaxDriftM
};

/// One measurement over a fixed number of ticks.
class NullOffsetMeter {
 public:
  /// ticks must be inside NullOffsetRanges.
  constexpr explicit NullOffsetMeter(std::uint32_t ticks = NullOffsetRanges::kMinTicks) : ticks_(ticks) {}

  /// One tick: the command given to the valve (before the sign) and the
  /// measured position. Ignored once done.
  constexpr void add(float command_v, float position_m) {
    if (n_ >= ticks_) return;
    if (n_ == 0) first_m_ = position_m;
    last_m_ = position_m;
    // Compensated sum: 10 000 commands of ~0.05 V keep their last digits.
    const float y = command_v - carry_v_;
    const float t = sum_v_ + y;
    carry_v_ = (t - sum_v_) - y;
    sum_v_ = t;
    ++n_;
  }

  /// The measurement so far.
  constexpr NullOffsetResult result() const {
    NullOffsetResult r{};
    r.ticks = n_;
    r.mean_v = n_ > 0 ? sum_v_ / static_cast<float>(n_) : 0.0f;
    r.drift_m = last_m_ - first_m_;
    r.done = n_ >= ticks_;
    r.at_rest = r.done && r.drift_m <= NullOffsetRanges::kMaxDriftM && r.drift_m >= -NullOffsetRanges::kMaxDriftM;
    return r;
  }

 private:
  std::uint32_t ticks_;
  std::uint32_t n_ = 0;
  float sum_v_ = 0.0f, carry_v_ = 0.0f;
  float first_m_ = 0.0f, last_m_ = 0.0f;
};

// A constant command is its own mean; a drift beyond 0.1 mm is not at rest.
static_assert([] {
  NullOffsetMeter m(200);
  for (int i = 0; i < 200; ++i) m.add(-0.05f, 0.25f);
  const NullOffsetResult r = m.result();
  NullOffsetMeter d(200);
  for (int i = 0; i < 200; ++i) d.add(0.0f, 0.25f + 1e-6f * static_cast<float>(i));
  return r.done && r.at_rest && r.mean_v > -0.0500001f && r.mean_v < -0.0499999f && !d.result().at_rest;
}());

}  // namespace aquaservo::technician
