// The end-of-stroke switch monitor: a tripped switch while the valve is
// driven is the stroke fault, at once and whatever the position sensor
// says. The switches (hal/end_switches.h) sit just inside each end stop,
// outside the soft limits, so a healthy loop never reaches them; a piston
// there while driven is a lying sensor (drift, a stuck code) or a runaway,
// and one more tick of drive moves it further. Undriven (DISABLED, a fault
// state with the valve off) a tripped switch is not a fault: an axis may
// rest on its end stop with the valve closed. Pure, interrupt-safe; kept
// apart from monitors.h so the sensor's monitors and this one stay separate.
#pragma once

#include <cstdint>

#include "aquaservo/supervisor/fault_code.h"
#include "aquaservo/supervisor/monitor_config.h"
#include "aquaservo/supervisor/monitors.h"
#include "aquaservo/supervisor/tick_io.h"

namespace aquaservo::supervisor {

/// TickInputs::end_switches bits.
inline constexpr std::uint8_t kEndSwitchLow = 1;   ///< the switch at stroke_min_m tripped
inline constexpr std::uint8_t kEndSwitchHigh = 2;  ///< the switch at stroke_max_m tripped

/// True when this tick's switches trip the stroke fault: a switch tripped,
/// the valve driven last tick (drove), and the stroke monitor enabled (the
/// switch is that monitor's second input; its debounce does not apply: a
/// switch is a hard limit and the piston is already past it).
constexpr bool end_switch_trips(const TickInputs& in, bool drove, const SupervisorConfig& cfg) {
  return in.end_switches != 0 && drove &&
         cfg.monitors[static_cast<std::size_t>(Monitor::kStrokeLimit)].enabled;
}

/// v with the stroke fault tripped and present (cause) and the limit
/// touched, when the switches trip it; else v unchanged. The stroke fault
/// keeps its configured reaction.
constexpr Verdict with_end_switches(Verdict v, const TickInputs& in, bool drove, const SupervisorConfig& cfg) {
  if (!end_switch_trips(in, drove, cfg)) return v;
  const std::uint32_t b = fault_bit(FaultCode::kStrokeLimit);
  v.tripped_mask |= b;
  v.cause_mask |= b;
  if (cfg.monitors[static_cast<std::size_t>(Monitor::kStrokeLimit)].reaction == Reaction::kDisable)
    v.disable_mask |= b;
  v.limit_touched = true;
  return v;
}

}  // namespace aquaservo::supervisor
