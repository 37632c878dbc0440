// The board contract: what a board backend provides on top of the loop's
// HAL (hal::Backend): bring-up, the serial link to the host, the tick
// source and the watchdog, plus the one entry point a board calls. It lives
// in the HAL so a backend can check itself against it (static_assert) and
// call the tick entry without the HAL depending on the application; the
// target application (firmware_app.h) is written against this concept
// only, and which board it runs on is chosen in CMake.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>

#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/protocol/messages.h"

namespace aquaservo::hal {

/// Entry point of the tick path. The application defines it; a board with
/// its own sampling hardware calls it from the sampling interrupt, and the
/// link calls it for every host sample. Runs in interrupt context.
extern "C" void aquaservo_on_tick();

/// Why the chip last reset, for boards that can read it from their reset
/// controller (optional: `ResetCause reset_cause() const`); the
/// application records it as the first fault-history entry.
enum class ResetCause : std::uint8_t {
  kPowerOn,   ///< supply came up
  kBrownOut,  ///< supply dipped below the brown-out level
  kWatchdog,  ///< the independent watchdog expired
  kOther,     ///< reset pin, software reset
};

/// A board = a loop backend plus the services the target application needs.
template <class B>
concept Board = Backend<B> &&
    requires(B& b, const B& cb, std::uint8_t& byte, const std::uint8_t* data, std::size_t n,
             const hal::SensorSample& s, bool masked) {
  /// Clocks, pins, link UART, time base. The valve enable stays off.
  { b.init() } -> std::same_as<void>;
  /// Non-blocking: true and one received byte, or false when none waits.
  { b.serial_read(byte) } -> std::same_as<bool>;
  /// Sends n bytes; blocks only while the UART drains (bounded by n).
  { b.serial_write(data, n) } -> std::same_as<void>;
  /// Processor-in-the-loop: switches the board to ticks paced by host
  /// samples for good (until reset): its own sampling interrupt stops, and
  /// a board with a physical valve holds the valve-enable line off from
  /// now on whatever the loop asks (the plant is on the host). The
  /// application calls it only on the master's explicit request, only in
  /// DISABLED. True once in link mode.
  { b.enter_link_mode() } -> std::same_as<bool>;
  /// Link mode only: the next read_sensors() returns s.
  { b.inject_sample(s) } -> std::same_as<void>;
  /// Main-context watchdog reload where no tick can: in link mode (the
  /// host paces the ticks, the valve is off) and during a bench (ticks
  /// masked, valve off). Not counted in valve_readback().watchdog_refreshes,
  /// which counts the loop's tick refreshes only.
  { b.service_watchdog() } -> std::same_as<void>;
  /// Starts the board's own 1 kHz sampling interrupt, which calls
  /// aquaservo_on_tick(). False when the board has no sensors of its own.
  { b.start_hardware_ticks() } -> std::same_as<bool>;
  /// Masks (true) or unmasks the tick interrupt around changes made from
  /// the main context.
  { b.mask_ticks(masked) } -> std::same_as<void>;
  /// Starts the independent watchdog (it cannot be stopped again). The
  /// application starts it before the valve can first be enabled on a
  /// board with its own tick source; its timeout protects the axis (a few
  /// ms, against 5 s for a full stroke at the valve's speed limit).
  { b.start_watchdog() } -> std::same_as<void>;
  /// Tick context: the timestamp() at which the running tick was due (its
  /// sampling instant), so the loop's timing records measure the wake-up
  /// latency from the hardware event. Link-paced ticks are due on arrival:
  /// timestamp() itself.
  { cb.tick_due_timestamp() } -> std::same_as<std::uint32_t>;
  /// The valve outputs as the board holds them (registers read back on a
  /// real board), for the host's kObserve request.
  { cb.valve_readback() } -> std::same_as<protocol::ObserveReply>;
  /// Which board this is, for the host's hello.
  { cb.board_id() } -> std::same_as<protocol::BoardId>;
};

}  // namespace aquaservo::hal
