// Issue 21: the valve command read back from the pin, not from the
// register just written. PA4 is DAC1_OUT1 and ADC12_IN4; ADC2 converts it
// on every TIM2 trigger (both images), and the supervisor's valve-output
// monitor compares that conversion with the code the loop wrote, within
// the converters' worst-case error (kValveReadbackToleranceCodes, from the
// DS8626 figures in stm32f4_scaling.h).
//  - A healthy part at its datasheet limits (DAC offset +-10 mV, gain
//    +-0.5 %, ADC error +-5 LSB) reads back within the tolerance at the
//    valve's lowest, centre and highest codes; a pin just beyond it does not.
//  - PA4 held at 0 V (a short), a DAC output that drives nothing (open,
//    the amplifier's input network pulls the pin to 0 V) and PA4 held at
//    VDDA each trip the DAC read-back fault within two ticks of an
//    enabled loop, which then goes FAULT_DISABLED: PB0 low, DAC at 2048.
//  - In link mode (TIM2 stopped) each host sample converts PA4 once by
//    software; a short is seen at the next host tick.
// Reading DOR1 (the register), as before, none of the faults is seen.
#include <cstdio>
#include <cstdlib>

#include "check.h"
#include "supervised_board.h"

using namespace aquaservo;
using W = supervisor::ControlWord;
using supervisor::FaultCode;
namespace s4 = hal::stm32f4;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {

using stm32model::hold_position;
stm32model::Supervised& sup = stm32model::g_supervised;

// The converters at their limits, both signs: the read-back of each code
// stays within the tolerance; returns the largest difference seen.
int healthy_limits() {
  stm32model::Model& m = stm32model::fresh_model();
  hal::Stm32f4Backend board;
  board.init();
  stm32model::g_on_tick = nullptr;
  hold_position(m, board.position_scale());
  CHECK(board.start_hardware_ticks());
  int worst = 0;
  for (const double sign : {1.0, -1.0}) {
    m.dac_offset_v = 0.010 * sign;
    m.dac_gain_error = 0.005 * sign;
    m.adc_error_lsb = 5.0 * sign;
    for (const std::int32_t code : {s4::kDacMinCode, std::int32_t{2048}, s4::kDacMaxCode}) {
      board.write_valve(code);
      m.advance_s(0.0011);  // one TIM2 trigger, one ADC2 conversion of PA4
      const hal::ValveReadback rb = board.output_readback();
      CHECK(rb.tolerance == s4::kValveReadbackToleranceCodes);
      worst = std::max(worst, std::abs(rb.code - code));
      CHECK(std::abs(rb.code - code) <= rb.tolerance);
    }
  }
  // Just beyond: the pin (tolerance + 3) counts above the code written.
  m.dac_offset_v = m.dac_gain_error = m.adc_error_lsb = 0.0;
  board.write_valve(2048);
  m.pa4_stuck_v = 3.3 * (2048 + s4::kValveReadbackToleranceCodes + 3) / 4095.0;
  m.advance_s(0.0011);
  CHECK(board.output_readback().code - 2048 > s4::kValveReadbackToleranceCodes);
  CHECK(m.adc2_conversions >= 7);
  CHECK(m.unmodelled_accesses == 0);
  return worst;
}

// An enabled loop, the converters at their positive limits; fault() breaks
// the pin after 20 ms. Returns the fault the supervisor took (kNone if none).
FaultCode run_with(void (*fault)(stm32model::Model&)) {
  stm32model::Model& m = stm32model::fresh_model();
  m.pa4_stuck_v = -1.0;  // the pin's state is kept over a power-on
  m.dac_output_open = false;
  m.dac_offset_v = 0.010;
  m.dac_gain_error = 0.005;
  m.adc_error_lsb = 5.0;
  hal::Stm32f4Backend board;
  board.init();
  loop::ControlLoop<hal::Stm32f4Backend> loop(board);
  sup.start(loop);
  hold_position(m, board.position_scale());
  CHECK(loop.configure(core::ControllerConfig{}) == core::ConfigError::kOk);
  stm32model::start_and_request(m, board, sup.word, W::kRequestActive, 0.020);
  if (sup.fault != FaultCode::kNone) std::printf("healthy run: fault %d after %d ticks\n", static_cast<int>(sup.fault), sup.ticks_to_fault);
  CHECK(sup.fault == FaultCode::kNone);  // healthy at the limits: no fault
  CHECK(board.valve_readback().valve_enabled);
  if (fault == nullptr) return sup.fault;
  sup.ticks = 0;
  fault(m);
  m.advance_s(0.005);
  if (sup.fault != FaultCode::kNone) {
    CHECK(sup.ticks_to_fault >= 1 && sup.ticks_to_fault <= 2);
    CHECK(!board.valve_readback().valve_enabled);      // PB0 low at the pin
    CHECK(board.valve_readback().valve_code == 2048);  // DOR1 at the closed centre
  }
  CHECK(!m.watchdog_expired);
  CHECK(m.unmodelled_accesses == 0);
  return sup.fault;
}

// Link mode (TIM2 stopped): each host sample starts the conversion by
// software, and the tick's read-back waits for it. A healthy pin raises
// nothing over 50 host ticks; PA4 shorted to 0 V trips the fault at the
// next one. Returns the fault taken.
FaultCode link_mode_case() {
  stm32model::Model& m = stm32model::fresh_model();
  m.pa4_stuck_v = -1.0;
  m.dac_output_open = false;
  m.dac_offset_v = 0.010;
  hal::Stm32f4Backend board;
  board.init();
  loop::ControlLoop<hal::Stm32f4Backend> loop(board);
  sup.start(loop);
  stm32model::g_on_tick = nullptr;  // the host paces the ticks
  CHECK(loop.configure(core::ControllerConfig{}) == core::ConfigError::kOk);
  CHECK(board.enter_link_mode());
  const hal::AdcScale adc = board.position_scale();
  const hal::SensorSample s{static_cast<std::int32_t>((stm32model::kHeldPositionM - adc.offset_m) / adc.metres_per_count), 0.0f, 0.0f,
                            false};
  const std::uint64_t before = m.adc2_conversions;
  for (int k = 0; k < 50; ++k) {
    board.inject_sample(s);
    sup.tick();
    m.advance_s(0.001);
  }
  CHECK(m.adc2_conversions == before + 50);  // one per host tick, none of TIM2's
  CHECK(sup.fault == FaultCode::kNone);
  m.pa4_stuck_v = 0.0;
  board.inject_sample(s);
  sup.tick();
  CHECK(m.unmodelled_accesses == 0);
  return sup.fault;
}

}  // namespace

int main() {
  const int worst = healthy_limits();
  std::printf("healthy part at the datasheet limits: largest read-back difference %d counts (tolerance %d)\n",
              worst, s4::kValveReadbackToleranceCodes);
  CHECK(run_with(nullptr) == FaultCode::kNone);
  const FaultCode shorted = run_with([](stm32model::Model& m) { m.pa4_stuck_v = 0.0; });
  const FaultCode open = run_with([](stm32model::Model& m) { m.dac_output_open = true; });
  const FaultCode high = run_with([](stm32model::Model& m) { m.pa4_stuck_v = 3.3; });
  std::printf("PA4 shorted to 0 V: fault %d; DAC output open: fault %d; PA4 at VDDA: fault %d\n",
              static_cast<int>(shorted), static_cast<int>(open), static_cast<int>(high));
  CHECK(shorted == FaultCode::kDacReadback);
  CHECK(open == FaultCode::kDacReadback);
  CHECK(high == FaultCode::kDacReadback);
  const FaultCode link = link_mode_case();
  std::printf("link mode, PA4 shorted to 0 V: fault %d\n", static_cast<int>(link));
  CHECK(link == FaultCode::kDacReadback);
  return test::finish("test_stm32f4_dac_readback");
}
