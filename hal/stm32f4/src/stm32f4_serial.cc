// USART2, the link to the host (RM0090 30): PA2 TX, PA3 RX (AF7, RX
// pulled up), 115200 8N1, transmit by polling TXE, receive by DMA into a
// ring. Part of the STM32F4 backend (stm32f4_backend.h).
#include "aquaservo/hal/stm32f4_serial.h"

#include "aquaservo/hal/stm32f4_backend.h"
#include "aquaservo/hal/stm32f4_core.h"

namespace aquaservo::hal {
namespace {

using mmio::reg;

constexpr std::uintptr_t kGpioa = 0x40020000;
constexpr std::uintptr_t kPupdr = 0x0C, kAfrl = 0x20;
constexpr std::uint32_t kModeAf = 2, kPullUp = 1;

// USART2 (30.6): BRR = PCLK1 / 115200 = 32 MHz / 115200 = 277.8 -> 278,
// 115108 Bd, 0.08 % slow (stm32f4_clock_tree.h asserts within 0.1 %).
constexpr std::uintptr_t kUsart2 = 0x40004400;
constexpr std::uintptr_t kUsartSr = 0x00, kUsartDr = 0x04, kUsartBrr = 0x08, kUsartCr1 = 0x0C;
constexpr std::uint32_t kUsartTxe = 1u << 7;
constexpr std::uint32_t kUsartUe = 1u << 13, kUsartTe = 1u << 3, kUsartRe = 1u << 2;
constexpr std::uint32_t kUsartBrr115200 = stm32f4::clock::kUsartBrr;
constexpr std::uintptr_t kUsartCr3 = 0x14;
constexpr std::uint32_t kUsartDmar = 1u << 6;
constexpr std::uint32_t kAf7 = 7;

// USART2 receive by DMA1 stream 5 (channel 4 = USART2_RX, RM0090 table 42)
// into a circular ring: each byte leaves the one-byte data register within
// a DMA transfer, whatever the CPU does (a tick, a reply being sent), so
// none is lost to an overrun (issue 21, defect 5). serial_read() takes
// bytes from the ring behind the DMA's write position (kRxRing - NDTR).
// 1024 bytes are 89 ms of line time at 115200 Bd: the main loop must look
// at least that often, which the longest stall (a 0.5 s parameter store)
// does not - but the host sends nothing while it waits for that reply.
constexpr std::uintptr_t kDma1 = 0x40026000;
constexpr std::uintptr_t kS5Cr = 0x10 + 0x18 * 5, kS5Ndtr = kS5Cr + 0x04, kS5Par = kS5Cr + 0x08,
                         kS5M0ar = kS5Cr + 0x0C;
constexpr std::uint32_t kDma1En = 1u << 21;
constexpr std::uint32_t kRxDmaCr = (4u << 25) | (1u << 16) /* PL medium */ | (1u << 10) /* MINC */ |
                                   (1u << 8) /* CIRC */ | (1u << 0) /* EN */;  // P2M, 8-bit
constexpr std::uint32_t kRxRing = 1024;
volatile std::uint8_t g_rx_ring[kRxRing];
std::uint32_t g_rx_tail = 0;  // main context only

}  // namespace

namespace stm32f4 {

void serial_init() {
  reg(kGpioa + kAfrl) = (reg(kGpioa + kAfrl) & ~(0xFFu << 8)) | (kAf7 << 8) | (kAf7 << 12);
  gpio_mode(kGpioa, 2, kModeAf);
  gpio_mode(kGpioa, 3, kModeAf);
  // PA3 (RX) pulled up: an unplugged adapter leaves the line idle (1), not
  // floating into noise that the parser would have to reject.
  reg(kGpioa + kPupdr) = (reg(kGpioa + kPupdr) & ~(3u << (2 * 3))) | (kPullUp << (2 * 3));
  reg(kUsart2 + kUsartBrr) = kUsartBrr115200;
  reg(kDma1 + kS5Cr) = 0;
  reg(kDma1 + kS5Par) = static_cast<std::uint32_t>(kUsart2 + kUsartDr);
  reg(kDma1 + kS5M0ar) = mmio::address_of(&g_rx_ring[0]);
  reg(kDma1 + kS5Ndtr) = kRxRing;
  reg(kDma1 + kS5Cr) = kRxDmaCr;
  g_rx_tail = 0;
  reg(kUsart2 + kUsartCr3) = kUsartDmar;
  reg(kUsart2 + kUsartCr1) = kUsartUe | kUsartTe | kUsartRe;
}

}  // namespace stm32f4

bool Stm32f4Backend::serial_read(std::uint8_t& byte) {
  const std::uint32_t head = (kRxRing - reg(kDma1 + kS5Ndtr)) % kRxRing;
  if (head == g_rx_tail) return false;
  byte = g_rx_ring[g_rx_tail];
  g_rx_tail = (g_rx_tail + 1) % kRxRing;
  return true;
}

// In link mode the main context is the watchdog's only refresher, and a
// reply of n bytes takes n x 87 us (the 44-byte hello reply 3.8 ms, beyond
// the shortest timeout): each byte reloads it there, so the longest gap a
// reply makes is one character. With board-timed ticks it does not: the
// tick alone proves the loop runs.
void Stm32f4Backend::serial_write(const std::uint8_t* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (link_mode_) service_watchdog();
    while ((reg(kUsart2 + kUsartSr) & kUsartTxe) == 0) {
    }
    reg(kUsart2 + kUsartDr) = data[i];
  }
}

}  // namespace aquaservo::hal
