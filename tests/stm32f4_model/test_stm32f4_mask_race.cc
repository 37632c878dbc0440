// Issue 21, defect 2: unmasking the tick must not run it on a transfer
// that completed while it was masked. The race: a DMA transfer-complete
// lands while the main context has the tick masked (heartbeat, control,
// setpoint frames all mask), mask_ticks(false) clears the stream's flags,
// and the NVIC's pending latch - set while the line was asserted - is
// still there, so the handler runs with TCIF0 = 0.
//
// 10^6 mask/unmask cycles; in cycle i a conversion sequence completes
// exactly after access (i mod P) + 1 from the start of the cycle, P the
// register accesses of one mask/unmask pair plus two, so completions land
// at every phase: before the mask, between every two accesses of the mask
// and of the unmask, and after it. Every tick that runs must see a valid
// sample and the supervisor (position-input monitor, debounce 1) must
// take no fault.
#include <cstdio>

#include "aquaservo/loop/control_loop.h"
#include "check.h"
#include "model_board.h"

using namespace aquaservo;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {

hal::Stm32f4Backend* g_board = nullptr;
loop::ControlLoop<hal::Stm32f4Backend>* g_loop = nullptr;
std::uint64_t g_ticks = 0, g_invalid = 0, g_faults = 0;

void on_tick() {
  ++g_ticks;
  if (g_board->read_sensors().position_code == hal::kInvalidPositionCode) ++g_invalid;
  const supervisor::TickOutputs out = g_loop->tick(
      loop::MasterInputs{supervisor::ControlWord::kRequestDisabled, true, false, 0.28f, 0});
  if (out.fault_taken != supervisor::FaultCode::kNone) ++g_faults;
}

}  // namespace

int main() {
  stm32model::Model& m = stm32model::fresh_model();
  hal::Stm32f4Backend board;
  board.init();
  loop::ControlLoop<hal::Stm32f4Backend> loop(board);
  g_board = &board;
  g_loop = &loop;
  stm32model::g_on_tick = on_tick;
  // A valid position (0.28 m) in every conversion.
  const hal::AdcScale adc = board.position_scale();
  const auto code = static_cast<std::int32_t>((0.28f - adc.offset_m) / adc.metres_per_count);
  m.adc_sequence = stm32model::conversions_for(code, hal::stm32f4::kOversampling);
  CHECK(loop.configure(core::ControllerConfig{}) == core::ConfigError::kOk);
  CHECK(board.start_hardware_ticks());
  CHECK(stm32model::run_one_tick(m));

  // Accesses of one mask/unmask pair with nothing completing.
  const std::uint64_t a0 = m.accesses;
  board.mask_ticks(true);
  board.mask_ticks(false);
  const std::uint64_t period = m.accesses - a0 + 2;
  std::printf("mask/unmask pair: %llu register accesses\n", static_cast<unsigned long long>(period - 2));

  constexpr int kCycles = 1000000;
  std::uint64_t masked_completions = 0;
  for (int i = 0; i < kCycles; ++i) {
    const std::uint64_t seq0 = m.adc_sequences, ticks0 = g_ticks;
    m.complete_after_accesses = static_cast<std::uint64_t>(i) % period + 1;
    board.mask_ticks(true);
    board.mask_ticks(false);
    m.advance_units(1);  // the last phase: right after the unmask
    if (m.adc_sequences > seq0 && g_ticks == ticks0) ++masked_completions;
  }
  std::printf("%d cycles: %llu ticks, %llu completions dropped as stale, %llu invalid samples, "
              "%llu faults\n", kCycles, static_cast<unsigned long long>(g_ticks),
              static_cast<unsigned long long>(masked_completions),
              static_cast<unsigned long long>(g_invalid), static_cast<unsigned long long>(g_faults));
  CHECK(g_invalid == 0);
  CHECK(g_faults == 0);
  CHECK(masked_completions > 0);          // the race was exercised...
  CHECK(g_ticks > 0);                     // ...and so were the normal ticks
  CHECK(m.unmodelled_accesses == 0);
  return test::finish("test_stm32f4_mask_race");
}
