// Analog position front end (RM0090 rev 19): the 4-20 mA transmitter's
// shunt voltage on ADC1_IN1 (PA1), converted kOversampling times per tick.
// TIM2's 1 kHz update (TRGO) starts one regular sequence of kOversampling
// conversions of IN1 (scan mode, 56-cycle sampling, 8.5 us each); DMA2
// stream 0 (channel 0 = ADC1) moves each result into g_codes, double-buffered;
// its transfer-complete interrupt sums the buffer and runs the tick. The
// conversions are hardware-timed: no software starts them, so their
// spacing does not depend on interrupt latency.
#include <cstdint>

#include "aquaservo/hal/ssi_frame.h"
#include "aquaservo/hal/stm32f4_backend.h"
#include "aquaservo/hal/stm32f4_position.h"
#include "aquaservo/hal/stm32f4_core.h"

namespace aquaservo::hal::stm32f4 {
namespace {

using mmio::reg;

constexpr std::uintptr_t kRccAhb1enr = 0x40023800 + 0x30, kRccApb2enr = 0x40023800 + 0x44;
constexpr std::uint32_t kDma2En = 1u << 22, kAdc1En = 1u << 8;
constexpr std::uintptr_t kGpioaModer = 0x40020000;
constexpr unsigned kPin = 1;  // PA1 = ADC1_IN1

// ADC1 (13.13), common registers at +0x300.
constexpr std::uintptr_t kAdc1 = 0x40012000;
constexpr std::uintptr_t kAdcSr = 0x00, kAdcCr1 = 0x04, kAdcCr2 = 0x08, kAdcSmpr2 = 0x10,
                         kAdcSqr1 = 0x2C, kAdcSqr2 = 0x30, kAdcSqr3 = 0x34, kAdcDr = 0x4C;
constexpr std::uintptr_t kAdcCcr = 0x40012300 + 0x04;
constexpr std::uint32_t kAdcOvr = 1u << 5;
constexpr std::uint32_t kAdcScan = 1u << 8;
constexpr std::uint32_t kAdcAdon = 1u << 0, kAdcDma = 1u << 8, kAdcDds = 1u << 9;
constexpr std::uint32_t kAdcExtselTim2Trgo = 6u << 24, kAdcExtenRising = 1u << 28;
constexpr unsigned kChannel = 1;
constexpr std::uint32_t kSample56Cycles = 3;  // SMPx = 011

// DMA2 stream 0 (10.5): ADC1 on channel 0.
constexpr std::uintptr_t kDma2 = 0x40026400;
constexpr std::uintptr_t kDmaLisr = 0x00, kDmaLifcr = 0x08;
constexpr std::uintptr_t kS0Cr = 0x10, kS0Ndtr = 0x14, kS0Par = 0x18, kS0M0ar = 0x1C, kS0M1ar = 0x20;
constexpr std::uint32_t kDmaEn = 1u << 0, kDmaTcie = 1u << 4, kDmaTeie = 1u << 2;
constexpr std::uint32_t kDmaCirc = 1u << 8, kDmaMinc = 1u << 10, kDmaDbm = 1u << 18, kDmaCt = 1u << 19;
constexpr std::uint32_t kDmaPsize16 = 1u << 11, kDmaMsize16 = 1u << 13, kDmaPlHigh = 2u << 16;
constexpr std::uint32_t kTcif0 = 1u << 5, kTeif0 = 1u << 3, kDmeif0 = 1u << 2, kFeif0 = 1u << 0,
                        kHtif0 = 1u << 4;
constexpr std::uint32_t kStream0Flags = kTcif0 | kTeif0 | kDmeif0 | kFeif0 | kHtif0;

// The DMA's destination, double-buffered (DBM): sequence n goes to buffer
// n mod 2, so the buffer a handler sums is one the DMA has completed and
// is not writing - a handler up to a period late reads a whole sequence,
// never one the next trigger is overwriting. Written by DMA2 only, read by
// the transfer-complete interrupt only.
volatile std::uint16_t g_codes[2][kOversampling];

// SQx fields: 5 bits each, SQ1..6 in SQR3, SQ7..12 in SQR2, SQ13..16 in SQR1.
std::uint32_t sequence_bits(int first, int count) {
  std::uint32_t v = 0;
  for (int i = 0; i < count; ++i)
    if (first + i < kOversampling) v |= kChannel << (5 * i);
  return v;
}

}  // namespace

void position_init() {
  reg(kRccAhb1enr) |= kDma2En;
  reg(kRccApb2enr) |= kAdc1En;
  mmio::barrier();
  reg(kGpioaModer) |= 3u << (2 * kPin);  // analog mode

  reg(kDma2 + kS0Cr) = 0;  // stream off before configuring it
  while ((reg(kDma2 + kS0Cr) & kDmaEn) != 0) {
  }
  reg(kDma2 + kDmaLifcr) = kStream0Flags;
  reg(kDma2 + kS0Par) = static_cast<std::uint32_t>(kAdc1 + kAdcDr);
  reg(kDma2 + kS0M0ar) = mmio::address_of(&g_codes[0][0]);
  reg(kDma2 + kS0M1ar) = mmio::address_of(&g_codes[1][0]);
  reg(kDma2 + kS0Ndtr) = kOversampling;
  reg(kDma2 + kS0Cr) = kDmaPsize16 | kDmaMsize16 | kDmaMinc | kDmaCirc | kDmaDbm | kDmaPlHigh |
                       kDmaTcie | kDmaTeie | kDmaEn;  // channel 0, peripheral to memory

  reg(kAdcCcr) = 0;  // ADCPRE = PCLK2 / 2 = 8 MHz (limit 36 MHz)
  reg(kAdc1 + kAdcSmpr2) = kSample56Cycles << (3 * kChannel);
  reg(kAdc1 + kAdcSqr3) = sequence_bits(0, 6);
  reg(kAdc1 + kAdcSqr2) = sequence_bits(6, 6);
  reg(kAdc1 + kAdcSqr1) = (static_cast<std::uint32_t>(kOversampling - 1) << 20) | sequence_bits(12, 4);
  reg(kAdc1 + kAdcCr1) = kAdcScan;
  // DMA + DDS: a request per conversion, every sequence. The DMA never
  // lets OVR set (it takes every conversion, circularly), so a tick whose
  // handler ran late is found by its timestamp (the backend), not here.
  reg(kAdc1 + kAdcCr2) = kAdcAdon | kAdcDma | kAdcDds | kAdcExtselTim2Trgo | kAdcExtenRising;
}

// The source first, then the NVIC's latch: the line is level-sensitive,
// so a latch cleared while TCIF0 is still set would pend again at once,
// and a latch left set after TCIF0 is cleared would run the handler on
// nothing (issue 21, defect 2). A transfer that completes between the two
// writes sets TCIF0 again and pends again: the handler then finds a
// complete buffer, a valid tick.
void position_clear_stale() {
  reg(kAdc1 + kAdcSr) = ~kAdcOvr;  // rc_w0
  reg(kDma2 + kDmaLifcr) = kStream0Flags;
  nvic_clear_pending(kPositionIrq);
}

}  // namespace aquaservo::hal::stm32f4

// DMA2 stream 0: the sequence's kOversampling results are in g_codes. An
// entry without TCIF0 or TEIF0 returns at once (no tick). An
// ADC overrun (a conversion lost, RM0090 13.8.1: the ADC then stops its DMA
// requests) or a DMA transfer error marks the sample invalid, so the loop
// faults safe; re-arming needs a reset (the fault latches anyway).
extern "C" void Position_IRQHandler() {
  namespace b = aquaservo::hal::stm32f4;
  using aquaservo::hal::mmio::reg;
  const std::uint32_t isr = reg(b::kDma2 + b::kDmaLisr);
  // No transfer completed and none failed: an entry with nothing to do
  // (a latch left from a masked completion) is not a tick.
  if ((isr & (b::kTcif0 | b::kTeif0)) == 0) return;
  reg(b::kDma2 + b::kDmaLifcr) = isr & b::kStream0Flags;
  const bool overrun = (reg(b::kAdc1 + b::kAdcSr) & b::kAdcOvr) != 0;
  const bool complete = (isr & b::kTcif0) != 0 && (isr & b::kTeif0) == 0;
  std::int32_t code = aquaservo::hal::kInvalidPositionCode;
  if (!overrun && complete) {
    // CT names the buffer the DMA fills now; the other one is the latest
    // complete sequence. Should CT flip during the sum (a handler a whole
    // period late, at the very end of the next sequence), sum again: the
    // new other buffer is complete and the next sequence is 1 ms away.
    std::uint32_t ct = reg(b::kDma2 + b::kS0Cr) & b::kDmaCt;
    code = b::sum_conversions(b::g_codes[ct != 0 ? 0 : 1], b::kOversampling);
    if ((reg(b::kDma2 + b::kS0Cr) & b::kDmaCt) != ct) {
      ct = reg(b::kDma2 + b::kS0Cr) & b::kDmaCt;
      code = b::sum_conversions(b::g_codes[ct != 0 ? 0 : 1], b::kOversampling);
    }
  }
  aquaservo::hal::position_ready(code);
}
