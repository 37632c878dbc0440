// A QEMU processor-in-the-loop board: the link side of a backend whose
// plant is on the host. Every sample arrives in a link frame, the loop
// ticks once on it, and the valve code goes back in the reply. The
// machine's own registers (a UART and a free-running timer) come from P:
//
//   P::kClockHz                              timestamp clock, Hz
//   P::init()                                UART and timer on
//   P::timestamp() -> uint32_t               free-running, counting up
//   P::serial_read(uint8_t&) -> bool         one byte if there is one
//   P::serial_write_byte(uint8_t)            one byte, waits for the UART
//
// The converters are the host's ideal ones (kIdealAdc / kIdealDac),
// reported in the hello reply, so a PIL run sees the codes of a SIL run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>

#include "aquaservo/hal/board_concept.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/protocol/messages.h"
#include "aquaservo/protocol/plant_side_codec.h"

namespace aquaservo::hal {

/// Link-paced board over peripherals P, reporting board id Id. Main
/// context only (no interrupts).
template <class P, protocol::BoardId Id>
class QemuLinkBoard {
 public:
  /// Timestamp clock, Hz.
  static constexpr std::uint32_t kClockHz = P::kClockHz;
  /// Timestamp counts per ns as the reduced fraction kStampNum / kStampDen
  /// (16 MHz: 2/125, 25 MHz: 1/40), so a stall converts exactly in 32 bits.
  static constexpr std::uint32_t kStampNum = kClockHz / std::gcd(kClockHz, 1000000000u);
  static constexpr std::uint32_t kStampDen = 1000000000u / std::gcd(kClockHz, 1000000000u);
  static_assert(protocol::kMaxPlantStallNs <= (0xFFFFFFFFu - kStampDen) / kStampNum);

  /// UART and timer on.
  void init() { P::init(); }

  // ---- hal::Backend (see backend_concept.h); all main context ----
  /// The sample the last link frame delivered. Under an injected compute
  /// stall (PIL overrun) it first spins for the stall, so the loop's
  /// compute time includes it.
  SensorSample read_sensors() {
    if (stall_stamps_ != 0) {
      const std::uint32_t t0 = timestamp();
      while (timestamp() - t0 < stall_stamps_) {
      }
      stall_stamps_ = 0;
    }
    return sample_;
  }
  /// Holds the DAC code for the reply frame (the host applies it).
  void write_valve(std::int32_t code) { valve_code_ = code; }
  /// Records the enable line; the host models it from the reply's fault.
  void set_valve_enabled(bool on) { valve_enabled_ = on; }
  /// Counted only: a watchdog here would time the host's pace.
  void refresh_watchdog() { ++watchdog_refreshes_; }
  /// Samples received so far.
  Tick now_ticks() const { return ticks_; }
  /// The machine's free-running timer.
  std::uint32_t timestamp() const { return P::timestamp(); }
  /// kClockHz.
  std::uint32_t timestamp_hz() const { return kClockHz; }
  /// The host's ideal 30-bit position converter.
  AdcScale position_scale() const { return kIdealAdc; }
  /// The host's ideal 31-bit bipolar valve converter.
  DacScale valve_scale() const { return kIdealDac; }

  // ---- hal::Board (board_concept.h); all main context ----
  /// One received byte, if the UART holds one; never blocks.
  bool serial_read(std::uint8_t& byte) { return P::serial_read(byte); }
  /// Sends n bytes, one at a time as the UART takes them.
  void serial_write(const std::uint8_t* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) P::serial_write_byte(data[i]);
  }
  /// Every tick is a host sample anyway; there is no physical valve.
  bool enter_link_mode() { return true; }
  /// No watchdog: nothing to service.
  void service_watchdog() {}
  /// Stores the host's sample for the coming tick, with the plant side
  /// inject_plant_side() gave for it (none otherwise).
  void inject_sample(const SensorSample& s) {
    sample_ = s;
    ++ticks_;
    plant_ = next_plant_;
    next_plant_ = {};
    // Rounded up: the stall is at least what the host asked for.
    stall_stamps_ = (plant_.stall_ns * kStampNum + kStampDen - 1) / kStampDen;
  }
  /// Link mode, supervised ticks (PIL fault injection): what the DAC
  /// output reads back as and the compute stall of the next tick.
  void inject_plant_side(const protocol::PlantSide& p) { next_plant_ = p; }
  /// The valve outputs as the supervisor reads them back: what the loop
  /// wrote, or the DAC output and enable the host reported for this tick.
  ValveReadback output_readback() const {
    return {plant_.readback_given ? plant_.readback_code : valve_code_,
            plant_.enable_given ? plant_.enable_readback : valve_enabled_};
  }
  /// No sensors of its own: every tick comes from a host sample.
  bool start_hardware_ticks() { return false; }
  /// Nothing to mask: there is no tick interrupt.
  void mask_ticks(bool) {}
  /// No watchdog: see refresh_watchdog().
  void start_watchdog() {}
  /// Every tick is paced by a host sample, so it is due when it runs.
  std::uint32_t tick_due_timestamp() const { return timestamp(); }
  /// What the loop last wrote to the valve outputs.
  protocol::ObserveReply valve_readback() const {
    return {valve_code_, valve_enabled_, watchdog_refreshes_};
  }
  /// Reported in the hello reply.
  protocol::BoardId board_id() const { return Id; }

 private:
  SensorSample sample_{};
  std::int32_t valve_code_ = 0;
  bool valve_enabled_ = false;
  Tick ticks_ = 0;
  std::uint32_t watchdog_refreshes_ = 0;
  protocol::PlantSide plant_{};       // this tick's plant side
  protocol::PlantSide next_plant_{};  // for the next inject_sample()
  std::uint32_t stall_stamps_ = 0;    // compute stall still to spin, timestamp units
};

}  // namespace aquaservo::hal
