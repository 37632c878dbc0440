// Issue 21: read-backs that see the pins, and the pins' idle levels.
//  - The valve-enable read-back is PB0's input register: with PB0 driven
//    high but the pin held low (a short, a dead driver), the supervised
//    tick that drives the valve trips the enable read-back fault. Reading
//    the output latch, as before, would not see it.
//  - PA3 (USART2 RX) has its pull-up on: an unplugged adapter reads idle
//    (1), not a floating line.
//  - The brown-out reset is at level 3 (2.7 V) in the option bytes, the
//    lowest supply at which the flash programs at x32.
#include "check.h"
#include "supervised_board.h"

using namespace aquaservo;
using W = supervisor::ControlWord;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

int main() {
  stm32model::Model& m = stm32model::fresh_model();
  hal::Stm32f4Backend board;
  board.init();
  loop::ControlLoop<hal::Stm32f4Backend> loop(board);
  stm32model::Supervised& sup = stm32model::g_supervised;
  sup.start(loop);
  stm32model::hold_position(m, board.position_scale());
  CHECK(loop.configure(core::ControllerConfig{}) == core::ConfigError::kOk);
  stm32model::start_and_request(m, board, sup.word, W::kRequestActive, 0.005);
  CHECK(sup.fault == supervisor::FaultCode::kNone);
  CHECK(sup.out.state == supervisor::DeviceState::kHold || sup.out.state == supervisor::DeviceState::kActive);
  CHECK(board.valve_readback().valve_enabled);

  m.force_pin('B', 0, 0);  // PB0 driven high, the pin stays low
  m.advance_s(0.003);
  CHECK(sup.fault == supervisor::FaultCode::kEnableReadback);
  CHECK(!board.valve_readback().valve_enabled);

  // PA3 pull-up (PUPDR bits 7:6 = 01) and the pin idles high.
  CHECK(((m.read(0x4002000C, 4) >> 6) & 3) == 1);
  CHECK(((m.read(0x40020010, 4) >> 3) & 1) == 1);
  // BOR level 3 in FLASH_OPTCR (BOR_LEV bits 3:2 = 00).
  CHECK(((m.read(0x40023C14, 4) >> 2) & 3) == 0);
  CHECK(m.unmodelled_accesses == 0);
  return test::finish("test_stm32f4_readback");
}
