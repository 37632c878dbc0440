// Board backend for QEMU's microbit machine (nRF51822, Cortex-M0, 16 MHz,
// 256 KiB flash, 16 KiB RAM): processor in the loop on an FPU-less part.
//
// As on the mps2-an386 image, the host plays the plant: each sample
// arrives over UART0 (nRF51 UART at 0x40002000, which QEMU connects to a
// pty or pipe), the loop ticks once and the valve code goes back in the
// reply; the converters are the host's ideal ones (kIdealAdc / kIdealDac).
// Time stamps are TIMER0 in 32-bit timer mode at the 16 MHz HFCLK, read by
// a capture task. Register offsets: nRF51 Series Reference Manual v3.0,
// UART chapter 29 and TIMER chapter 18, as QEMU 7.2 models them
// (hw/char/nrf51_uart.c: ENABLE must be 4, TXD is taken only after
// STARTTX, RXDRDY is raised again by a read of RXD while bytes remain).
#pragma once

#include <cstddef>
#include <cstdint>

#include "aquaservo/hal/board_concept.h"
#include "aquaservo/hal/backend_concept.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/hal/qemu_link_board.h"
#include "aquaservo/protocol/messages.h"
#include "cortex_m.h"

namespace aquaservo::hal {

/// nRF51 UART0 and TIMER0 under QEMU's microbit machine. Main context only.
struct MicrobitPeripherals {
  /// HFCLK, the TIMER's base clock with prescaler 0.
  static constexpr std::uint32_t kClockHz = 16000000;

  /// UART0 on (ENABLE = 4), receiver and transmitter started; TIMER0 in
  /// 32-bit timer mode from 0.
  static void init() {
    reg(kUart0 + kUartEnable) = 4;
    reg(kUart0 + kUartBaudrate) = kBaud115200;
    reg(kUart0 + kUartStartRx) = 1;
    reg(kUart0 + kUartStartTx) = 1;
    reg(kTimer0 + kTimerStop) = 1;
    reg(kTimer0 + kTimerMode) = 0;     // timer, not counter
    reg(kTimer0 + kTimerBitmode) = 3;  // 32 bit
    reg(kTimer0 + kTimerPrescaler) = 0;
    reg(kTimer0 + kTimerClear) = 1;
    reg(kTimer0 + kTimerStart) = 1;
  }
  /// Counter value now: a capture into CC[0], then its read.
  static std::uint32_t timestamp() {
    reg(kTimer0 + kTimerCapture0) = 1;
    return reg(kTimer0 + kTimerCc0);
  }
  /// One received byte, if the receiver holds one; never blocks. The
  /// event is cleared before RXD is read, so a byte still queued behind
  /// it raises it again.
  static bool serial_read(std::uint8_t& byte) {
    if (reg(kUart0 + kUartRxdRdy) == 0) return false;
    reg(kUart0 + kUartRxdRdy) = 0;
    byte = static_cast<std::uint8_t>(reg(kUart0 + kUartRxd));
    return true;
  }
  /// Sends one byte and waits until the transmitter has taken it.
  static void serial_write_byte(std::uint8_t b) {
    reg(kUart0 + kUartTxdRdy) = 0;
    reg(kUart0 + kUartTxd) = b;
    while (reg(kUart0 + kUartTxdRdy) == 0) {
    }
  }

 private:
  static volatile std::uint32_t& reg(std::uintptr_t a) { return cortex_m::reg(a); }

  static constexpr std::uintptr_t kUart0 = 0x40002000;
  static constexpr std::uintptr_t kUartStartRx = 0x000, kUartStartTx = 0x008, kUartRxdRdy = 0x108,
                                  kUartTxdRdy = 0x11C, kUartEnable = 0x500, kUartRxd = 0x518,
                                  kUartTxd = 0x51C, kUartBaudrate = 0x524;
  static constexpr std::uint32_t kBaud115200 = 0x01D7E000;  // RM v3.0 BAUDRATE table
  static constexpr std::uintptr_t kTimer0 = 0x40008000;
  static constexpr std::uintptr_t kTimerStart = 0x000, kTimerStop = 0x004, kTimerClear = 0x00C,
                                  kTimerCapture0 = 0x040, kTimerMode = 0x504, kTimerBitmode = 0x508,
                                  kTimerPrescaler = 0x510, kTimerCc0 = 0x540;
};

/// microbit processor-in-the-loop board. Main context only (no interrupts).
class QemuMicrobitBackend : public QemuLinkBoard<MicrobitPeripherals, protocol::BoardId::kQemuMicrobit> {
 public:
  /// No FPU: the image's control step runs in fixed point (app::StepScalar).
  static constexpr bool kHasFpu = false;
  /// What 16 KiB of RAM leaves the loop's records (hal::memory_sizes; the
  /// values are CMake cache variables, hal/CMakeLists.txt; docs/target.md,
  /// "What 16 KiB of RAM cut").
  struct MemorySizes {
    /// Trace capture depth, ticks (AQUASERVO_M0_TRACE_DEPTH).
    static constexpr std::size_t kTraceDepth = AQUASERVO_M0_TRACE_DEPTH;
    /// Timing histogram sub-bucket bits (AQUASERVO_M0_TIMING_SUB_BITS).
    static constexpr unsigned kTimingSubBits = AQUASERVO_M0_TIMING_SUB_BITS;
  };
};

static_assert(Backend<QemuMicrobitBackend>);
static_assert(Board<QemuMicrobitBackend>);

}  // namespace aquaservo::hal
