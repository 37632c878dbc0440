// Fault codes, the monitors that raise them, and the two fault reactions.
// Pure constants; interrupt-safe.
#pragma once

#include <cstdint>

namespace aquaservo::supervisor {

/// What a monitor does when its debounce trips (CiA 408: fault reaction
/// per fault, Moog 0x2830).
enum class Reaction : std::uint8_t {
  kHold = 0,     ///< FAULT_HOLD: the loop holds the position captured at the fault
  kDisable = 1,  ///< FAULT_DISABLED: valve enable off, DAC at the closed centre
};

/// The monitors, one configuration each (see monitor_config.h).
enum class Monitor : std::uint8_t {
  kPositionInput = 0,  ///< code outside the converter range, NAMUR live zero, SSI error bit
  kFrozenSensor,       ///< code unchanged while the estimate moves
  kInnovation,         ///< normalised innovation CUSUM (observer only)
  kFollowingError,     ///< |r - y| outside the window
  kStrokeLimit,        ///< position beyond a soft stroke limit
  kValveOutput,        ///< DAC or enable read-back differs from what was written
  kOverrun,            ///< a tick's compute time exceeded its period
  kMissedTicks,        ///< ticks missed in a row
  kLinkTimeout,        ///< ACTIVE and no valid command or heartbeat
  kValveDirection,     ///< the axis moves against a sustained valve command (reversed valve)
  kCount,              ///< number of monitors (not a monitor)
};

/// Number of monitors.
inline constexpr std::size_t kMonitorCount = static_cast<std::size_t>(Monitor::kCount);

/// Fault codes as recorded in the fault history and sent on the link.
/// 0 is "no fault". Values are wire values: never renumber.
enum class FaultCode : std::uint8_t {
  kNone = 0,
  kPositionRange = 1,     ///< ADC code outside [min_code, max_code]
  kPositionLiveZero = 2,  ///< 4-20 mA input <= 3.6 mA or >= 21 mA (NAMUR NE 43)
  kPositionSsiError = 3,  ///< SSI frame error/status bit set
  kRatesInvalid = 4,      ///< measured estimator: rate sensors missing, NaN or beyond bounds
  kSensorFrozen = 5,      ///< frozen sensor
  kInnovation = 6,        ///< observer innovation implausible
  kFollowingError = 7,    ///< following error beyond the window for the delay
  kStrokeLimit = 8,       ///< position beyond a soft stroke limit
  kDacReadback = 9,       ///< DAC read-back differs from the code written
  kEnableReadback = 10,   ///< valve-enable read-back differs from the line driven
  kOverrun = 11,          ///< tick compute time exceeded the period
  kMissedTicks = 12,      ///< N ticks missed in a row
  kLinkTimeout = 13,      ///< no valid command or heartbeat in ACTIVE
  kValveDirection = 14,   ///< travel against a sustained valve command beyond the threshold
};

/// Highest defined monitor fault code.
inline constexpr std::uint8_t kMaxFaultCode = 14;

/// Why the chip last reset, as a board that can tell records it: the first
/// fault-history entry after boot (tick 0, value 0). Outside the monitor
/// codes (no monitor, no fault bit, no reaction); wire values.
inline constexpr std::uint8_t kResetWatchdog = 0x40;  ///< the independent watchdog expired
inline constexpr std::uint8_t kResetBrownOut = 0x41;  ///< supply below the brown-out level
inline constexpr std::uint8_t kResetPowerOn = 0x42;   ///< power-on
inline constexpr std::uint8_t kResetOther = 0x43;     ///< reset pin or software reset
/// Recorded after the reset cause: the board's main clock did not start
/// and it runs on its backup (STM32F4: no HSE crystal, PLL from the HSI RC).
inline constexpr std::uint8_t kBootBackupClock = 0x44;
/// True for the boot codes above (reset causes, backup clock).
constexpr bool is_reset_code(std::uint8_t c) { return c >= kResetWatchdog && c <= kBootBackupClock; }

/// Bit of a fault code in a 32-bit fault mask (bit 0 unused).
constexpr std::uint32_t fault_bit(FaultCode c) {
  return std::uint32_t{1} << static_cast<std::uint8_t>(c);
}

/// The monitor whose configuration governs fault code c.
constexpr Monitor monitor_of(FaultCode c) {
  switch (c) {
    case FaultCode::kSensorFrozen: return Monitor::kFrozenSensor;
    case FaultCode::kInnovation: return Monitor::kInnovation;
    case FaultCode::kFollowingError: return Monitor::kFollowingError;
    case FaultCode::kStrokeLimit: return Monitor::kStrokeLimit;
    case FaultCode::kDacReadback: case FaultCode::kEnableReadback: return Monitor::kValveOutput;
    case FaultCode::kOverrun: return Monitor::kOverrun;
    case FaultCode::kMissedTicks: return Monitor::kMissedTicks;
    case FaultCode::kLinkTimeout: return Monitor::kLinkTimeout;
    case FaultCode::kValveDirection: return Monitor::kValveDirection;
    default: return Monitor::kPositionInput;
  }
}

}  // namespace aquaservo::supervisor
