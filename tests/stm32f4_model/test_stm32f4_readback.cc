// Issue 21: read-backs that see the pins, and the pins' idle levels.
//  - The valve-enable read-back is PB0's input register: with PB0 driven
//    high but the pin held low (a short, a dead driver), the supervised
//    tick that drives the valve trips the enable read-back fault. Reading
//    the output latch, as before, would not see it.
//  - PA3 (USART2 RX) has its pull-up on: an unplugged adapter reads idle
//    (1), not a floating line.
//  - The brown-out reset is at level 3 (2.7 V) in the option bytes, the
//    lowest supply at which the flash programs at x32.
#include "aquaservo/loop/control_loop.h"
#include "check.h"
#include "model_board.h"

using namespace aquaservo;
using W = supervisor::ControlWord;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {

loop::ControlLoop<hal::Stm32f4Backend>* g_loop = nullptr;
std::uint16_t g_word = W::kRequestDisabled;
supervisor::TickOutputs g_out{};
supervisor::FaultCode g_fault = supervisor::FaultCode::kNone;

void on_tick() {
  g_out = g_loop->tick(loop::MasterInputs{g_word, true, false, 0.28f, 0});
  if (g_out.fault_taken != supervisor::FaultCode::kNone) g_fault = g_out.fault_taken;
}

}  // namespace

int main() {
  stm32model::Model& m = stm32model::fresh_model();
  hal::Stm32f4Backend board;
  board.init();
  loop::ControlLoop<hal::Stm32f4Backend> loop(board);
  g_loop = &loop;
  stm32model::g_on_tick = on_tick;
  const hal::AdcScale adc = board.position_scale();
  m.adc_sequence = stm32model::conversions_for(
      static_cast<std::int32_t>((0.28f - adc.offset_m) / adc.metres_per_count), hal::stm32f4::kOversampling);
  CHECK(loop.configure(core::ControllerConfig{}) == core::ConfigError::kOk);
  stm32model::start_and_request(m, board, g_word, W::kRequestActive, 0.005);
  CHECK(g_fault == supervisor::FaultCode::kNone);
  CHECK(g_out.state == supervisor::DeviceState::kHold || g_out.state == supervisor::DeviceState::kActive);
  CHECK(board.valve_readback().valve_enabled);

  m.force_pin('B', 0, 0);  // PB0 driven high, the pin stays low
  m.advance_s(0.003);
  CHECK(g_fault == supervisor::FaultCode::kEnableReadback);
  CHECK(!board.valve_readback().valve_enabled);

  // PA3 pull-up (PUPDR bits 7:6 = 01) and the pin idles high.
  CHECK(((m.read(0x4002000C, 4) >> 6) & 3) == 1);
  CHECK(((m.read(0x40020010, 4) >> 3) & 1) == 1);
  // BOR level 3 in FLASH_OPTCR (BOR_LEV bits 3:2 = 00).
  CHECK(((m.read(0x40023C14, 4) >> 2) & 3) == 0);
  CHECK(m.unmodelled_accesses == 0);
  return test::finish("test_stm32f4_readback");
}
