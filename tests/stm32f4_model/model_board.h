// Shared by the register-model tests: the model powered on with the
// backend's interrupt handlers registered, and helpers to run ticks.
#pragma once

#include <cstdint>

#include "aquaservo/hal/stm32f4_backend.h"
#include "aquaservo/hal/stm32f4_position.h"
#include "stm32f4_model.h"

extern "C" void Position_IRQHandler();

namespace aquaservo::stm32model {

/// What the application's aquaservo_on_tick() does in a test.
inline void (*g_on_tick)() = nullptr;

/// Powers the model on and registers the front end's tick handler.
inline Model& fresh_model() {
  Model& m = model();
  m.handlers.clear();
  m.handlers[hal::stm32f4::kPositionIrq] = Position_IRQHandler;
  if (hal::stm32f4::kHasPositionStart)
    m.handlers[hal::stm32f4::kPositionStartIrq] = hal::stm32f4::kPositionStartHandler;
  m.power_on();
  return m;
}

/// The 12-bit conversions whose sum is code (n conversions per tick).
inline std::vector<std::uint16_t> conversions_for(std::int32_t code, int n) {
  std::vector<std::uint16_t> v(static_cast<std::size_t>(n), static_cast<std::uint16_t>(code / n));
  for (int i = 0; i < code % n; ++i) ++v[static_cast<std::size_t>(i)];
  return v;
}

/// Lets time pass until the tick handler has run once more (at most 12 periods).
inline bool run_one_tick(Model& m) {
  const std::uint64_t before = m.entries(hal::stm32f4::kPositionIrq);
  for (int i = 0; i < 1200 && m.entries(hal::stm32f4::kPositionIrq) == before; ++i)
    m.advance_s(10e-6);
  return m.entries(hal::stm32f4::kPositionIrq) == before + 1;
}

/// Starts the ticks and the watchdog, lets 5 ms of DISABLED ticks pass,
/// then sets the master's control word to word (the tick masked for the
/// write, as the application does) and lets run_s pass.
inline void start_and_request(Model& m, hal::Stm32f4Backend& board, std::uint16_t& control_word,
                              std::uint16_t word, double run_s) {
  board.start_hardware_ticks();
  board.start_watchdog();
  m.advance_s(0.005);
  board.mask_ticks(true);
  control_word = word;
  board.mask_ticks(false);
  m.advance_s(run_s);
}

}  // namespace aquaservo::stm32model

extern "C" inline void aquaservo_on_tick_model() {
  if (aquaservo::stm32model::g_on_tick != nullptr) aquaservo::stm32model::g_on_tick();
}
