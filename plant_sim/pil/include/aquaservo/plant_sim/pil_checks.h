// What the host accepts from a target. A target is a peer, not a
// component the host controls: every field it reports (converter scalings,
// clock, valve codes, estimates, fault codes) is checked here before the
// host uses it, and a session with a target that reports an impossible
// value is refused with a one-line reason. Host-only, pure.
#pragma once

#include <string>

#include "aquaservo/hal/converters.h"
#include "aquaservo/protocol/messages.h"

namespace aquaservo::plant_sim {

/// Physical bounds the checks use.
struct TargetLimits {
  /// The valve card takes +/-10 V; a DAC whose full range maps beyond
  /// +/-10.5 V (5 % for the rounding of a real amplifier's end codes,
  /// e.g. the STM32 board's 9.997 V) is not a valve DAC.
  static constexpr double kMaxValveV = 10.5;
  /// And it must reach at least +/-9.5 V, or the loop's authority is lost.
  static constexpr double kMinValveReachV = 9.5;
  /// Clock of the target's timestamps: at least 1 kHz (one count per tick)
  /// and at most 1 GHz (no Cortex-M runs faster).
  static constexpr std::uint32_t kMinTimestampHz = 1000;
  static constexpr std::uint32_t kMaxTimestampHz = 1000000000;
  /// The position ADC must span the stroke [0, 0.5] m with less than 1 mm
  /// short at either end and at most 10 m beyond it (a finite transducer).
  static constexpr double kStrokeSlackM = 1e-3;
  static constexpr double kMaxSpanM = 10.0;
  /// Estimates beyond 10x any physical state are a diverged or lying target.
  static constexpr float kMaxEstimate = 1.0e4f;
};

/// Checks a hello reply: a known board, a plausible clock, an ADC that
/// spans the stroke with a finite positive step, a DAC whose codes map to
/// the valve card's +/-10 V. False with a one-line reason in why.
bool check_hello(const protocol::HelloReply& h, std::string& why);

/// Checks a command reply against the board's DAC (already checked by
/// check_hello): a valve code inside [min_code, max_code], finite bounded
/// estimates, a fault code the loop defines.
bool check_command(const protocol::CommandReply& c, const hal::DacScale& dac, std::string& why);

/// Checks an observe reply: a valve code inside the DAC's range.
bool check_observe(const protocol::ObserveReply& o, const hal::DacScale& dac, std::string& why);

}  // namespace aquaservo::plant_sim
