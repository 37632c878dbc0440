// The valve and polarity test a technician runs before closing the loop:
// an open-loop command of a small voltage for a short, bounded time, fed
// the measured position each tick (read -> step -> write), stopped at its
// duration or as soon as the piston has travelled its travel limit from
// where it started (at 80 % of it: the rest is the piston's stopping
// room). From the travel it reports the direction the piston
// moved and the measured velocity gain (m/s per V, the plant's Kqa when
// the valve is wired as the parameter set says). A negative gain is a
// reversed valve: the parameter to change is valve.sign.
//
// Gain estimate: the command is a voltage step, so on the paper's plant
// y(t) = Kqa u (t - 2 delta / wn) + a transient that decays with
// exp(-delta wn t) (55 ms at the nominal plant). The first settle_ticks are
// skipped; over the rest the slope is the difference of the mean position
// of its second and first halves over the time between their centres.
// That needs only two float sums of positions relative to the start (no
// cancellation of large sums, no libm) and averages the sensor noise down:
// with 5 um noise and 200-tick halves the slope's noise is ~2.5 um/s.
// Pure, constexpr, NaN-proof.
#pragma once

#include <cstdint>

namespace aquaservo::technician {

/// Accepted ranges of a valve test's settings.
struct ValveTestRanges {
  static constexpr float kMinVoltageV = 0.05f;  ///< |command|: above a valve's null offset
  static constexpr float kMaxVoltageV = 2.0f;   ///< a fifth of the card's 10 V: a small, slow move
  static constexpr std::uint32_t kMinTicks = 100;   ///< 0.1 s at 1 kHz
  static constexpr std::uint32_t kMaxTicks = 2000;  ///< 2 s at 1 kHz
  static constexpr float kMinTravelM = 0.0005f;  ///< 0.5 mm: 100x a 5 um noise
  static constexpr float kMaxTravelM = 0.02f;    ///< 20 mm
};

/// Settings of one valve test.
struct ValveTestConfig {
  float voltage_v = 0.5f;                ///< command, volts; its sign is the direction asked
  std::uint32_t duration_ticks = 700;    ///< longest run, ticks
  std::uint32_t settle_ticks = 300;      ///< ticks skipped before the gain window
  float travel_limit_m = 0.005f;         ///< the piston stays within this of its start, metres
};

/// Why a start was refused (the link's detail byte).
enum class ValveTestError : std::uint8_t {
  kOk = 0,
  kVoltage = 1,   ///< |voltage| outside [0.05, 2] V
  kDuration = 2,  ///< duration outside [100, 2000] ticks
  kSettle = 3,    ///< settle time not below the duration minus 20 ticks of window
  kTravel = 4,    ///< travel limit outside [0.5, 20] mm
  kRoom = 5,      ///< the travel limit would take the piston past a soft limit
};

/// The reason as a phrase (for the host's error line). Pure.
constexpr const char* describe(ValveTestError e) {
  switch (e) {
    case ValveTestError::kOk: return "ok";
    case ValveTestError::kVoltage: return "voltage outside [0.05, 2] V in magnitude";
    case ValveTestError::kDuration: return "duration outside [100, 2000] ticks (0.1 to 2 s)";
    case ValveTestError::kSettle: return "settle time leaves less than 20 ticks to measure";
    case ValveTestError::kTravel: return "travel limit outside [0.5, 20] mm";
    case ValveTestError::kRoom: return "travel limit reaches past a soft limit from here";
  }
  return "unknown reason";
}

/// Checks c for an axis at position_m inside soft limits [soft_min_m,
/// soft_max_m]: the travel limit must fit on both sides (a reversed valve
/// moves the other way). Pure.
constexpr ValveTestError check_start(const ValveTestConfig& c, float soft_min_m, float soft_max_m,
                                     float position_m) {
  using R = ValveTestRanges;
  const float mag = c.voltage_v < 0.0f ? -c.voltage_v : c.voltage_v;
  if (!(mag >= R::kMinVoltageV && mag <= R::kMaxVoltageV)) return ValveTestError::kVoltage;
  if (!(c.duration_ticks >= R::kMinTicks && c.duration_ticks <= R::kMaxTicks)) return ValveTestError::kDuration;
  if (!(c.settle_ticks + 20u <= c.duration_ticks)) return ValveTestError::kSettle;
  if (!(c.travel_limit_m >= R::kMinTravelM && c.travel_limit_m <= R::kMaxTravelM)) return ValveTestError::kTravel;
  if (!(position_m - c.travel_limit_m > soft_min_m && position_m + c.travel_limit_m < soft_max_m))
    return ValveTestError::kRoom;
  return ValveTestError::kOk;
}

/// Why the test is not (or no longer) driving the valve.
enum class ValveTestState : std::uint8_t {
  kRunning = 0,  ///< driving the command
  kDone = 1,     ///< duration elapsed
  kTravel = 2,   ///< travel limit reached: stopped early
};

/// What a test measured.
struct ValveTestResult {
  std::uint32_t ticks = 0;          ///< ticks driven
  float travel_m = 0.0f;            ///< last position minus the start, metres (signed)
  float velocity_mps = 0.0f;        ///< measured steady velocity, m/s (0 without a full window)
  float gain_mps_per_v = 0.0f;      ///< velocity / command, m/s per V (negative: reversed)
  bool gain_valid = false;          ///< a full window was measured
};

/// The test. One instance per loop; not interrupt-safe to share.
class ValveTest {
 public:
  /// c must have passed check_start().
  constexpr explicit ValveTest(const ValveTestConfig& c = {}) : c_(c) {}

  /// One control period: the command while running, 0 V once stopped. O(1).
  constexpr float step(float position_m) {
    if (state_ != ValveTestState::kRunning) return 0.0f;
    if (tick_ == 0) start_m_ = position_m;
    const float d = position_m - start_m_;
    const float stop_m = kStopFraction * c_.travel_limit_m;
    if (!(d < stop_m && d > -stop_m)) {
      state_ = ValveTestState::kTravel;  // NaN stops too
    } else if (tick_ >= c_.duration_ticks) {
      state_ = ValveTestState::kDone;
    }
    if (tick_ > 0) last_m_ = d;
    if (state_ != ValveTestState::kRunning) return 0.0f;
    // Window halves: [settle, settle + half) and [settle + half, end).
    if (tick_ >= c_.settle_ticks) {
      const std::uint32_t half = (c_.duration_ticks - c_.settle_ticks) / 2u;
      const std::uint32_t i = tick_ - c_.settle_ticks;
      if (i < half) { sum1_m_ += d; ++n1_; }
      else if (i < 2u * half) { sum2_m_ += d; ++n2_; }
    }
    ++tick_;
    return c_.voltage_v;
  }

  /// Running, or why it stopped.
  constexpr ValveTestState state() const { return state_; }
  /// Stops it now (a monitor, an abort): the next step() writes 0 V.
  constexpr void stop() {
    if (state_ == ValveTestState::kRunning) state_ = ValveTestState::kTravel;
  }

  /// What it measured so far. The gain needs both halves full (n1 == n2).
  constexpr ValveTestResult result() const {
    ValveTestResult r{};
    r.ticks = tick_;
    r.travel_m = last_m_;
    if (n1_ > 0 && n1_ == n2_) {
      const float dt_s = static_cast<float>(n1_) * kTickS;  // between the halves' centres
      r.velocity_mps = (sum2_m_ - sum1_m_) / static_cast<float>(n1_) / dt_s;
      r.gain_mps_per_v = r.velocity_mps / c_.voltage_v;
      r.gain_valid = true;
    }
    return r;
  }

 private:
  static constexpr float kTickS = 1e-3f;  // the loop's period (core::kControlPeriodS)
  // The command stops once the measured travel reaches this share of the
  // limit: the rest is for the piston to come to rest (at 2 V on the
  // nominal plant, ~20 um per tick of latency plus ~20 um of coasting)
  // and for the sensor's noise, so the true travel stays inside the limit.
  static constexpr float kStopFraction = 0.8f;
  ValveTestConfig c_;
  ValveTestState state_ = ValveTestState::kRunning;
  std::uint32_t tick_ = 0;
  float start_m_ = 0.0f;
  float last_m_ = 0.0f;
  float sum1_m_ = 0.0f, sum2_m_ = 0.0f;
  std::uint32_t n1_ = 0, n2_ = 0;
};

}  // namespace aquaservo::technician
