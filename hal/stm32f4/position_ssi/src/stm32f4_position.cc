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
//
// No busy-waiting (issue 21, defect 5): TIM2's 1 kHz update interrupt
// only starts the frame - DMA2 stream 3 (channel 3, SPI1_TX) feeds the two
// clocking words, stream 2 (channel 3, SPI1_RX) stores the two received
// words - and returns within a microsecond or two. The tick is stream 2's
// transfer-complete interrupt, which finds the whole frame in memory. So
// the main context (the USART2 ring, the link) runs while the frame is
// clocked in.
#include <cstdint>

#include "aquaservo/hal/ssi_frame.h"
#include "aquaservo/hal/stm32f4_backend.h"
#include "aquaservo/hal/stm32f4_core.h"
#include "aquaservo/hal/stm32f4_position.h"

namespace aquaservo::hal::stm32f4 {
namespace {

using mmio::reg;

constexpr std::uintptr_t kRccAhb1enr = 0x40023800 + 0x30, kRccApb2enr = 0x40023800 + 0x44;
constexpr std::uint32_t kSpi1En = 1u << 12, kDma2En = 1u << 22;
constexpr std::uintptr_t kGpioa = 0x40020000;
constexpr std::uintptr_t kModer = 0x00, kAfrl = 0x20;
constexpr unsigned kSckPin = 5, kMisoPin = 6;
constexpr std::uint32_t kAf5 = 5, kModeAf = 2;

// SPI1 (28.5)
constexpr std::uintptr_t kSpi1 = 0x40013000;
constexpr std::uintptr_t kSpiCr1 = 0x00, kSpiCr2 = 0x04, kSpiDr = 0x0C;
constexpr std::uint32_t kCpol = 1u << 1, kMstr = 1u << 2, kSpe = 1u << 6, kSsi = 1u << 8,
                        kSsm = 1u << 9, kDff16 = 1u << 11;
constexpr std::uint32_t kRxdmaen = 1u << 0, kTxdmaen = 1u << 1;

// TIM2 (18.4): update interrupt enable and flag.
constexpr std::uintptr_t kTim2 = 0x40000000;
constexpr std::uintptr_t kTimDier = 0x0C, kTimSr = 0x10;
constexpr std::uint32_t kUie = 1u << 0, kUif = 1u << 0;

// DMA2 (10.5): stream 2 = SPI1_RX, stream 3 = SPI1_TX, both channel 3
// (table 43). Stream x registers at 0x10 + 0x18 x; flags of streams 2/3 in
// LISR/LIFCR at bits 16.. and 22...
constexpr std::uintptr_t kDma2 = 0x40026400;
constexpr std::uintptr_t kDmaLisr = 0x00, kDmaLifcr = 0x08;
constexpr std::uintptr_t stream(unsigned s) { return kDma2 + 0x10 + 0x18 * s; }
constexpr std::uintptr_t kSxCr = 0x00, kSxNdtr = 0x04, kSxPar = 0x08, kSxM0ar = 0x0C;
constexpr std::uint32_t kDmaEn = 1u << 0, kDmaTeie = 1u << 2, kDmaTcie = 1u << 4;
constexpr std::uint32_t kDirM2p = 1u << 6, kDmaMinc = 1u << 10, kPsize16 = 1u << 11,
                        kMsize16 = 1u << 13, kPlHigh = 2u << 16, kChannel3 = 3u << 25;
constexpr std::uint32_t kRxStreamFlags = 0x3Du << 16, kTxStreamFlags = 0x3Du << 22;
constexpr std::uint32_t kTcif2 = 1u << 21, kTeif2 = 1u << 19;

// The frame: written by DMA2 stream 2, read by its interrupt only. The
// transmitted words only clock the bus (MOSI is not connected).
volatile std::uint16_t g_rx[2];
const volatile std::uint16_t g_tx[2] = {0xFFFF, 0xFFFF};

constexpr std::uint32_t kRxCr = kChannel3 | kPlHigh | kMsize16 | kPsize16 | kDmaMinc | kDmaTcie | kDmaTeie;
constexpr std::uint32_t kTxCr = kChannel3 | kPlHigh | kMsize16 | kPsize16 | kDmaMinc | kDirM2p;

}  // namespace

void position_init() {
  reg(kRccApb2enr) |= kSpi1En;
  reg(kRccAhb1enr) |= kDma2En;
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
  reg(stream(2) + kSxPar) = static_cast<std::uint32_t>(kSpi1 + kSpiDr);
  reg(stream(3) + kSxPar) = static_cast<std::uint32_t>(kSpi1 + kSpiDr);
  reg(stream(2) + kSxM0ar) = mmio::address_of(&g_rx[0]);
  reg(stream(3) + kSxM0ar) = mmio::address_of(&g_tx[0]);
  reg(kTim2 + kTimDier) = kUie;
}

// A frame that completed while masked is dropped like the analog
// sequence (flags, then the NVIC latch); an update that came while masked
// starts no frame late, off the trigger grid: the next update starts one.
void position_clear_stale() {
  reg(kDma2 + kDmaLifcr) = kRxStreamFlags | kTxStreamFlags;
  nvic_clear_pending(kPositionIrq);
  reg(kTim2 + kTimSr) = ~kUif;  // rc_w0
  nvic_clear_pending(kPositionStartIrq);
}

}  // namespace aquaservo::hal::stm32f4

// TIM2 update: start one frame. Both streams are re-armed (a normal-mode
// stream disables itself at the end of its transfer); a stream still
// enabled means the previous frame never finished (a stuck SPI): its tick
// then reports an invalid sample instead of starting another.
extern "C" void Position_Start_IRQHandler() {
  namespace b = aquaservo::hal::stm32f4;
  using aquaservo::hal::mmio::reg;
  reg(b::kTim2 + b::kTimSr) = ~b::kUif;  // rc_w0
  if ((reg(b::stream(2) + b::kSxCr) & b::kDmaEn) != 0) {
    aquaservo::hal::position_ready(aquaservo::hal::kInvalidPositionCode);
    return;
  }
  const std::uint32_t stale = reg(b::kSpi1 + b::kSpiDr);  // drop a stale word (RXNE clear)
  (void)stale;
  reg(b::kSpi1 + b::kSpiCr2) = 0;
  reg(b::kDma2 + b::kDmaLifcr) = b::kRxStreamFlags | b::kTxStreamFlags;
  reg(b::stream(2) + b::kSxNdtr) = 2;
  reg(b::stream(3) + b::kSxNdtr) = 2;
  reg(b::stream(2) + b::kSxCr) = b::kRxCr | b::kDmaEn;
  reg(b::stream(3) + b::kSxCr) = b::kTxCr | b::kDmaEn;
  reg(b::kSpi1 + b::kSpiCr2) = b::kRxdmaen | b::kTxdmaen;  // RX first, then TX starts the clock
}

// DMA2 stream 2 complete: the frame is in g_rx; decode it and run the
// tick. No transfer complete (a latch from a masked frame): no tick. A
// transfer error is an invalid sample: the loop faults safe.
extern "C" void Position_IRQHandler() {
  namespace b = aquaservo::hal::stm32f4;
  using aquaservo::hal::mmio::reg;
  const std::uint32_t isr = reg(b::kDma2 + b::kDmaLisr);
  if ((isr & (b::kTcif2 | b::kTeif2)) == 0) return;
  reg(b::kDma2 + b::kDmaLifcr) = isr & b::kRxStreamFlags;
  const bool ok = (isr & b::kTeif2) == 0;
  aquaservo::hal::position_ready(ok ? b::decode_spi_words(b::g_rx[0], b::g_rx[1])
                                    : aquaservo::hal::kInvalidPositionCode);
}
