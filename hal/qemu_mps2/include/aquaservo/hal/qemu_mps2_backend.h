// Board backend for QEMU's mps2-an386 machine: processor in the loop.
//
// The emulated board has no position sensor or valve: the host harness
// plays the plant. Each sample arrives over UART0 (CMSDK APB UART at
// 0x40004000, exposed by QEMU as a pty or pipe), the loop ticks once, and
// the valve code goes back in the reply. Its converters are the host's
// ideal ones (hal::kIdealAdc / kIdealDac), reported to the host in the
// hello reply, so a PIL run sees exactly the codes of a host SIL run.
// Time stamps come from CMSDK timer 0 at the 25 MHz system clock.
#pragma once

#include <cstddef>
#include <cstdint>

#include "aquaservo/hal/board_concept.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/hal/end_switches.h"
#include "aquaservo/protocol/messages.h"
#include "aquaservo/protocol/plant_side_codec.h"
#include "cortex_m.h"

namespace aquaservo::hal {

/// mps2-an386 processor-in-the-loop board. Main context only (no interrupts).
class QemuMps2Backend {
 public:
  /// System (and peripheral) clock of the AN386 image.
  static constexpr std::uint32_t kSysclkHz = 25000000;
  /// One timestamp count, ns (exact: 40).
  static constexpr std::uint32_t kNsPerStamp = 1000000000u / kSysclkHz;
  static_assert(kNsPerStamp * kSysclkHz == 1000000000u);
  static_assert(protocol::kMaxPlantStallNs <= 0xFFFFFFFFu - kNsPerStamp);
  /// Link rate programmed into the UART; QEMU does not pace the bytes.
  static constexpr std::uint32_t kBaud = 115200;

  /// UART0 on, timer 0 free-running from 0xFFFFFFFF downwards.
  void init() {
    reg(kUart0 + kUartBauddiv) = kSysclkHz / kBaud;
    reg(kUart0 + kUartCtrl) = kUartTxEn | kUartRxEn;
    reg(kTimer0 + kTimerCtrl) = 0;
    reg(kTimer0 + kTimerReload) = 0xFFFFFFFFu;
    reg(kTimer0 + kTimerValue) = 0xFFFFFFFFu;
    reg(kTimer0 + kTimerCtrl) = kTimerEnable;
  }

  // ---- hal::Backend (see backend_concept.h); all main context ----
  /// The sample the last link frame delivered. Under an injected compute
  /// stall (PIL overrun) it first spins for the stall, so the loop's
  /// compute time includes it as the host-sim backend's timestamp does.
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
  /// Counted only: a watchdog on this board would time the host's pace.
  void refresh_watchdog() { ++watchdog_refreshes_; }
  /// Samples received so far.
  Tick now_ticks() const { return ticks_; }
  /// Timer 0 counts down at kSysclkHz; inverted so it counts up.
  std::uint32_t timestamp() const { return ~reg(kTimer0 + kTimerValue); }
  /// 25 MHz: one count is 40 instructions under QEMU -icount shift=0.
  std::uint32_t timestamp_hz() const { return kSysclkHz; }
  /// The host's ideal 30-bit position converter.
  AdcScale position_scale() const { return kIdealAdc; }
  /// The host's ideal 31-bit bipolar valve converter.
  DacScale valve_scale() const { return kIdealDac; }

  // ---- hal::Board (board_concept.h); all main context ----
  /// One received byte, if UART0 holds one; never blocks.
  bool serial_read(std::uint8_t& byte) {
    if ((reg(kUart0 + kUartState) & kUartRxFull) == 0) return false;
    byte = static_cast<std::uint8_t>(reg(kUart0 + kUartData));
    return true;
  }
  /// Sends n bytes, waiting for the 1-byte transmit buffer between them.
  void serial_write(const std::uint8_t* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      while ((reg(kUart0 + kUartState) & kUartTxFull) != 0) {
      }
      reg(kUart0 + kUartData) = data[i];
    }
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
    // Rounded up: the stall is at least what the host asked for (32-bit:
    // the request is at most protocol::kMaxPlantStallNs).
    stall_stamps_ = (plant_.stall_ns + kNsPerStamp - 1) / kNsPerStamp;
  }
  /// Link mode, supervised ticks (PIL fault injection): what the DAC
  /// output reads back as and the compute stall of the next tick; the
  /// converters are simulated on the host, as the position sensor is.
  void inject_plant_side(const protocol::PlantSide& p) { next_plant_ = p; }
  /// The valve outputs as the supervisor reads them back: what the loop
  /// wrote, or the DAC output and enable the host reported for this tick.
  ValveReadback output_readback() const {
    return {plant_.readback_given ? plant_.readback_code : valve_code_,
            plant_.enable_given ? plant_.enable_readback : valve_enabled_};
  }
  /// The end-of-stroke switches the host's plant reported for this tick
  /// (both open on a tick without a plant-side message).
  EndSwitches end_switches() const { return {plant_.end_switch_low, plant_.end_switch_high}; }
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
  protocol::BoardId board_id() const { return protocol::BoardId::kQemuMps2An386; }

 private:
  static volatile std::uint32_t& reg(std::uintptr_t a) { return cortex_m::reg(a); }

  // CMSDK APB UART (Arm DDI0479C 4.3) and timer (4.4) register offsets.
  static constexpr std::uintptr_t kUart0 = 0x40004000;
  static constexpr std::uintptr_t kUartData = 0x00, kUartState = 0x04, kUartCtrl = 0x08,
                                  kUartBauddiv = 0x10;
  static constexpr std::uint32_t kUartTxFull = 1u << 0, kUartRxFull = 1u << 1;
  static constexpr std::uint32_t kUartTxEn = 1u << 0, kUartRxEn = 1u << 1;
  static constexpr std::uintptr_t kTimer0 = 0x40000000;
  static constexpr std::uintptr_t kTimerCtrl = 0x00, kTimerValue = 0x04, kTimerReload = 0x08;
  static constexpr std::uint32_t kTimerEnable = 1u << 0;

  SensorSample sample_{};
  std::int32_t valve_code_ = 0;
  bool valve_enabled_ = false;
  Tick ticks_ = 0;
  std::uint32_t watchdog_refreshes_ = 0;
  protocol::PlantSide plant_{};       // this tick's plant side
  protocol::PlantSide next_plant_{};  // for the next inject_sample()
  std::uint32_t stall_stamps_ = 0;    // compute stall still to spin, timestamp units
};

static_assert(Backend<QemuMps2Backend>);
static_assert(HasEndSwitches<QemuMps2Backend>);
static_assert(Board<QemuMps2Backend>);

}  // namespace aquaservo::hal
