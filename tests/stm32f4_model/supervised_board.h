// Shared by the register-model tests that run the supervised loop on the
// backend (the read-backs, the clock security system): the master's side
// of each tick, what the supervisor did, and the axis held still.
#pragma once

#include <cstdint>

#include "aquaservo/hal/ssi_frame.h"
#include "aquaservo/loop/control_loop.h"
#include "model_board.h"

namespace aquaservo::stm32model {

/// The position the tests hold the axis at, metres; also the setpoint.
inline constexpr float kHeldPositionM = 0.28f;

/// A test's supervised loop, as the tick interrupt runs it.
struct Supervised {
  loop::ControlLoop<hal::Stm32f4Backend>* loop = nullptr;
  std::uint16_t word = supervisor::ControlWord::kRequestDisabled;  ///< the master's control word
  supervisor::TickOutputs out{};                                   ///< the last tick's outputs
  supervisor::FaultCode fault = supervisor::FaultCode::kNone;      ///< the first fault taken
  int ticks = 0;             ///< ticks run (a test may zero it)
  int ticks_to_fault = -1;   ///< the value of ticks at that fault's tick

  /// Runs l on every tick from now on, DISABLED requested, no fault seen.
  void start(loop::ControlLoop<hal::Stm32f4Backend>& l);
  /// One tick of the loop with the master's word and the held setpoint.
  void tick() {
    out = loop->tick(loop::MasterInputs{word, true, false, kHeldPositionM, 0});
    ++ticks;
    if (out.fault_taken != supervisor::FaultCode::kNone && fault == supervisor::FaultCode::kNone) {
      fault = out.fault_taken;
      ticks_to_fault = ticks;
    }
  }
};

/// The one supervised loop of a test.
inline Supervised g_supervised;

inline void Supervised::start(loop::ControlLoop<hal::Stm32f4Backend>& l) {
  *this = Supervised{};
  loop = &l;
  g_on_tick = [] { g_supervised.tick(); };
}

/// The axis held at kHeldPositionM for whichever front end the image has
/// (ADC conversions, or the transducer's SSI frame).
inline void hold_position(Model& m, const hal::AdcScale& adc) {
  const auto code = static_cast<std::int32_t>((kHeldPositionM - adc.offset_m) / adc.metres_per_count);
  m.adc_sequence = conversions_for(code, hal::stm32f4::kOversampling);
  m.ssi_word = hal::ssi_word(static_cast<std::uint32_t>(code), false, hal::stm32f4::kSsiFormat);
}

}  // namespace aquaservo::stm32model
