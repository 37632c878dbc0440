// The host side of the link for the register-model tests: frames go into
// the model's USART2 RX line at 115200 Bd, replies are parsed out of what
// the firmware transmitted, while the application's main loop polls.
#pragma once

#include <cstring>
#include <optional>

#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/frame_sequence.h"
#include "stm32f4_model.h"

namespace aquaservo::stm32model {

/// Sends raw (numbered when it commands) and runs poll() (with model time passing) until a reply frame
/// arrives or timeout_s of model time pass.
/// The host's frame sequence number (protocol/frame_sequence.h): every
/// commanding frame exchange() sends carries the next one.
inline std::uint32_t g_host_sequence = 0;

template <class App>
std::optional<protocol::Frame> exchange(Model& m, App& app, const protocol::Wire& raw, double timeout_s) {
  const protocol::Wire w = protocol::with_sequence(raw, ++g_host_sequence);
  for (std::size_t i = 0; i < w.size; ++i) m.uart_receive(w.bytes[i]);
  protocol::FrameParser parser;
  std::size_t seen = m.uart_tx.size();
  const double end = m.now_s() + timeout_s;
  while (m.now_s() < end) {
    app.poll();
    m.advance_s(20e-6);
    for (; seen < m.uart_tx.size(); ++seen)
      if (parser.push(m.uart_tx[seen]) == protocol::ParseResult::kFrame) {
        protocol::Frame f = parser.frame();
        m.uart_tx.clear();
        return f;
      }
  }
  return std::nullopt;
}

}  // namespace aquaservo::stm32model
