// The end-of-stroke switches: two digital inputs, one just inside each end
// stop, that open when the TRUE piston passes them whatever the position
// sensor says. They are the supervisor's second opinion on the stroke: a
// sensor that drifts or sticks keeps the loop's idea of the position inside
// the soft limits while the piston runs on; the switch sees the piston.
//
// Wiring a user of industrial drives expects: normally-closed contacts to
// ground with the input pulled up, so an actuated switch and a broken wire
// both read "tripped" (fail-safe). Every backend provides end_switches();
// a board or test double without them reads both open (never tripped)
// through read_end_switches().
#pragma once

#include <concepts>
#include <cstdint>

namespace aquaservo::hal {

/// This tick's end-of-stroke switches: true = tripped (the piston is past
/// the switch, towards its end stop, or the wire is broken).
struct EndSwitches {
  bool low = false;   ///< the switch just inside stroke_min_m (retracted end)
  bool high = false;  ///< the switch just inside stroke_max_m (extended end)
};

/// A backend with end-of-stroke switches: `EndSwitches end_switches() const`,
/// sampled in the tick context with the position sensor.
template <class B>
concept HasEndSwitches = requires(const B& b) {
  { b.end_switches() } -> std::same_as<EndSwitches>;
};

/// The switches of b, or both untripped where the backend has none.
template <class B>
EndSwitches read_end_switches(const B& b) {
  if constexpr (HasEndSwitches<B>) return b.end_switches();
  else return {};
}

/// The switches as the supervisor's TickInputs::end_switches bits: bit 0
/// low, bit 1 high.
constexpr std::uint8_t end_switch_bits(const EndSwitches& s) {
  return static_cast<std::uint8_t>((s.low ? 1u : 0u) | (s.high ? 2u : 0u));
}

}  // namespace aquaservo::hal
