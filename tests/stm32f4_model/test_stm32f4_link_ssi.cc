// Issue 21, defect 5: with the SSI front end, no byte of the link is lost
// while ticks run. 10^5 frames arrive back to back on USART2 at 115200 Bd
// (one character every 86.8 us) while the 1 kHz ticks read the
// transducer: each tick clocks a 32-bit SSI frame (64 us at 500 kHz) and
// then computes for kTickComputeS (an assumed 30 us: some 480 cycles of
// the supervised tick at 16 MHz). A tick that busy-waits for its frame
// holds the CPU for 94 us, longer than one character, and the one-byte
// data register overruns; frames clocked by DMA and a receive ring filled
// by DMA lose nothing. The main loop polls every 20 us.
#include <cstdio>

#include "aquaservo/hal/ssi_frame.h"
#include "aquaservo/protocol/device_codec.h"
#include "aquaservo/protocol/frame.h"
#include "check.h"
#include "model_board.h"

using namespace aquaservo;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {

constexpr double kTickComputeS = 30e-6;
hal::Stm32f4Backend* g_board = nullptr;
std::uint64_t g_ticks = 0, g_valid = 0;
std::int32_t g_expected = 0;

void on_tick() {
  ++g_ticks;
  if (g_board->read_sensors().position_code == g_expected) ++g_valid;
  stm32model::model().advance_s(kTickComputeS);
}

}  // namespace

int main() {
  stm32model::Model& m = stm32model::fresh_model();
  // The transducer's word for count 305000 (0.28 m at 1 um past its 25 mm null zone).
  const std::uint32_t word = hal::ssi_word(305000, false, hal::stm32f4::kSsiFormat);
  g_expected = hal::stm32f4::decode_spi_words(static_cast<std::uint16_t>(word >> 16),
                                              static_cast<std::uint16_t>(word));
  CHECK(g_expected == 305000);
  m.ssi_word = word;
  hal::Stm32f4Backend board;
  board.init();
  g_board = &board;
  stm32model::g_on_tick = on_tick;
  CHECK(board.start_hardware_ticks());

  const protocol::Wire w = protocol::encode(protocol::Control{supervisor::ControlWord::kRequestDisabled});
  constexpr int kFrames = 100000;
  for (int i = 0; i < kFrames; ++i)
    for (std::size_t k = 0; k < w.size; ++k) m.uart_receive(w.bytes[k]);
  protocol::FrameParser parser;
  std::uint64_t frames = 0, bad = 0, bytes = 0;
  const double end_s = m.now_s() + kFrames * w.size * 10.0 / 115200.0 + 0.1;
  while (m.now_s() < end_s && frames < kFrames) {
    std::uint8_t b = 0;
    while (board.serial_read(b)) {
      ++bytes;
      const protocol::ParseResult r = parser.push(b);
      if (r == protocol::ParseResult::kFrame) ++frames;
      else if (r != protocol::ParseResult::kNeedMore) ++bad;
    }
    m.advance_s(20e-6);
  }
  std::printf("%llu frames (%llu bytes) received, %llu bad, %llu bytes lost, during %llu ticks (%llu valid SSI samples)\n",
              static_cast<unsigned long long>(frames), static_cast<unsigned long long>(bytes),
              static_cast<unsigned long long>(bad), static_cast<unsigned long long>(m.uart_bytes_lost),
              static_cast<unsigned long long>(g_ticks), static_cast<unsigned long long>(g_valid));
  CHECK(frames == kFrames);
  CHECK(bad == 0);
  CHECK(m.uart_bytes_lost == 0);
  CHECK(g_ticks > 1000 && g_valid == g_ticks);
  CHECK(m.unmodelled_accesses == 0);
  return test::finish("test_stm32f4_link_ssi");
}
