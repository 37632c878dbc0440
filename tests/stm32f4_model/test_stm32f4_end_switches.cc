// Issue 16: the end-of-stroke switches on the STM32F407 board, on the
// register model. PC0 (stroke_min_m) and PC1 (stroke_max_m) are inputs
// with the pull-up on, each held at 0 by a normally-closed contact:
//  - healthy switches (contacts closed) read open and the driven axis runs
//    without a fault;
//  - an actuated high switch (contact open, the pull-up wins) trips the
//    stroke fault within the tick that sees it, valve off, while the
//    position sensor still reads mid-stroke (0.28 m);
//  - a broken wire on the low switch reads the same: tripped (fail-safe);
//  - undriven (DISABLED) a tripped switch is no fault.
#include "check.h"
#include "supervised_board.h"

using namespace aquaservo;
using W = supervisor::ControlWord;
using F = supervisor::FaultCode;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

int main() {
  stm32model::Model& m = stm32model::fresh_model();
  hal::Stm32f4Backend board;
  board.init();
  // Pins: PC0/PC1 inputs (MODER 00) with the pull-up (PUPDR 01), GPIOC clocked.
  CHECK((m.read(0x40023830, 4) & (1u << 2)) != 0);
  CHECK((m.read(0x40020800, 4) & 0xFu) == 0);
  CHECK((m.read(0x4002080C, 4) & 0xFu) == 0x5u);
  CHECK(!board.end_switches().low && !board.end_switches().high);
  m.end_switch_high_open = true;
  CHECK(!board.end_switches().low && board.end_switches().high);
  m.end_switch_high_open = false;

  loop::ControlLoop<hal::Stm32f4Backend> loop(board);
  stm32model::Supervised& sup = stm32model::g_supervised;
  sup.start(loop);
  stm32model::hold_position(m, board.position_scale());
  CHECK(loop.configure(core::ControllerConfig{}) == core::ConfigError::kOk);

  // DISABLED with the high switch tripped: no fault.
  m.end_switch_high_open = true;
  stm32model::start_and_request(m, board, sup.word, W::kRequestDisabled, 0.005);
  CHECK(sup.fault == F::kNone);
  CHECK(sup.out.state == supervisor::DeviceState::kDisabled);
  m.end_switch_high_open = false;

  // Driven, both switches healthy: no fault for 20 ticks.
  sup.word = W::kRequestActive;
  m.advance_s(0.020);
  CHECK(sup.fault == F::kNone);
  CHECK(board.valve_readback().valve_enabled);

  // The high switch actuated: the stroke fault in the first tick that sees it.
  m.end_switch_high_open = true;
  sup.ticks = 0;
  m.advance_s(0.003);
  CHECK(sup.fault == F::kStrokeLimit);
  CHECK(sup.ticks_to_fault == 1);
  CHECK(!board.valve_readback().valve_enabled);

  // Reset undriven, drive again: a broken wire on the low switch trips too.
  m.end_switch_high_open = false;
  sup.word = W::kRequestDisabled | W::kFaultReset;
  m.advance_s(0.003);
  CHECK(sup.out.state == supervisor::DeviceState::kDisabled);
  sup.word = W::kRequestActive;
  sup.fault = F::kNone;
  m.advance_s(0.005);
  CHECK(sup.fault == F::kNone && board.valve_readback().valve_enabled);
  m.end_switch_low_open = true;
  sup.ticks = 0;
  m.advance_s(0.003);
  CHECK(sup.fault == F::kStrokeLimit && sup.ticks_to_fault == 1);
  CHECK(!board.valve_readback().valve_enabled);
  CHECK(m.unmodelled_accesses == 0);
  return test::finish("test_stm32f4_end_switches");
}
