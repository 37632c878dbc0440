// SSI position front end (RM0090 rev 19): a magnetostrictive transducer
// read once per tick over SPI1 as master, receive only in effect (MOSI is
// not routed to a pin). Pins: PA5 = SPI1_SCK (AF5) to an RS-422 line
// driver for the transducer's CLK+/CLK-, PA6 = SPI1_MISO (AF5) from an
// RS-422 receiver on DATA+/DATA- (fail-safe biased, so an open cable
// reads 1s, which do not decode). CPOL 1 (clock idles high, as SSI
// requires), CPHA 0: the first falling edge makes the transducer latch its
// position and is the "latch bit"; each later falling edge samples the bit
// the transducer put out on the rising edge before. Two 16-bit words = 32
// clocks per frame (64 us at 500 kHz), then the clock stays high for the
// rest of the tick, far longer than any transducer's monoflop time.
#include <cstdint>

#include "aquaservo/hal/ssi_frame.h"
#include "aquaservo/hal/stm32f4_backend.h"
#include "aquaservo/hal/stm32f4_position.h"
#include "aquaservo/hal/stm32f4_core.h"

namespace aquaservo::hal::stm32f4 {
namespace {

using mmio::reg;

constexpr std::uintptr_t kRccApb2enr = 0x40023800 + 0x44;
constexpr std::uint32_t kSpi1En = 1u << 12;
constexpr std::uintptr_t kGpioa = 0x40020000;
constexpr std::uintptr_t kModer = 0x00, kAfrl = 0x20;
constexpr unsigned kSckPin = 5, kMisoPin = 6;
constexpr std::uint32_t kAf5 = 5, kModeAf = 2;

// SPI1 (28.5)
constexpr std::uintptr_t kSpi1 = 0x40013000;
constexpr std::uintptr_t kSpiCr1 = 0x00, kSpiSr = 0x08, kSpiDr = 0x0C;
constexpr std::uint32_t kCpol = 1u << 1, kMstr = 1u << 2, kSpe = 1u << 6, kSsi = 1u << 8,
                        kSsm = 1u << 9, kDff16 = 1u << 11;
constexpr std::uint32_t kRxne = 1u << 0, kTxe = 1u << 1, kBsy = 1u << 7;

// TIM2 (18.4): update interrupt enable and flag.
constexpr std::uintptr_t kTim2 = 0x40000000;
constexpr std::uintptr_t kTimDier = 0x0C, kTimSr = 0x10;
constexpr std::uint32_t kUie = 1u << 0, kUif = 1u << 0;

// Bound on each status poll: a frame takes 32 bit times of 32 core cycles
// (at 500 kHz); 4096 polls of >= 4 cycles outlast the slowest clock (125 kHz,
// 4096 cycles per frame) so a stuck SPI ends as an invalid sample, not a hang.
constexpr int kPolls = 4096;

bool wait(std::uint32_t mask, bool set) {
  for (int i = 0; i < kPolls; ++i)
    if (((reg(kSpi1 + kSpiSr) & mask) != 0) == set) return true;
  return false;
}

}  // namespace

void position_init() {
  reg(kRccApb2enr) |= kSpi1En;
  mmio::barrier();
  reg(kGpioa + kAfrl) = (reg(kGpioa + kAfrl) & ~(0xFFu << (4 * kSckPin))) | (kAf5 << (4 * kSckPin)) |
                        (kAf5 << (4 * kMisoPin));
  std::uint32_t m = reg(kGpioa + kModer);
  m &= ~((3u << (2 * kSckPin)) | (3u << (2 * kMisoPin)));
  m |= (kModeAf << (2 * kSckPin)) | (kModeAf << (2 * kMisoPin));
  reg(kGpioa + kModer) = m;
  reg(kSpi1 + kSpiCr1) = kCpol | kMstr | kSsi | kSsm | kDff16 |
                         (static_cast<std::uint32_t>(kSsiBaudField) << 3);
  reg(kSpi1 + kSpiCr1) |= kSpe;  // the clock idles high once enabled
  reg(kTim2 + kTimDier) = kUie;
}

void position_clear_stale() {}

}  // namespace aquaservo::hal::stm32f4

// TIM2 update: read one frame (both words queued back to back so the clock
// runs without a gap), decode it, run the tick. A poll that times out is
// an invalid sample: the loop faults safe.
extern "C" void Position_IRQHandler() {
  namespace b = aquaservo::hal::stm32f4;
  using aquaservo::hal::mmio::reg;
  reg(b::kTim2 + b::kTimSr) = ~b::kUif;  // rc_w0
  const std::uint32_t stale = reg(b::kSpi1 + b::kSpiDr);  // drop a stale word (RXNE clear)
  (void)stale;
  reg(b::kSpi1 + b::kSpiDr) = 0xFFFF;
  bool ok = b::wait(b::kTxe, true);
  reg(b::kSpi1 + b::kSpiDr) = 0xFFFF;
  ok = ok && b::wait(b::kRxne, true);
  const auto first = static_cast<std::uint16_t>(reg(b::kSpi1 + b::kSpiDr));
  ok = ok && b::wait(b::kRxne, true);
  const auto second = static_cast<std::uint16_t>(reg(b::kSpi1 + b::kSpiDr));
  ok = ok && b::wait(b::kBsy, false);
  aquaservo::hal::position_ready(ok ? b::decode_spi_words(first, second)
                                    : aquaservo::hal::kInvalidPositionCode);
}
