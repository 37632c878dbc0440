// The jog action of `aquasim board` (docs/technician.md): in ACTIVE, a
// jog frame at --jog-velocity every 10 ms for --jog-seconds (the board's
// deadman, half its link timeout, stops the axis with the profile's
// deceleration if they stop coming), then the release, 100 ms of
// heartbeats for the stop, and the labelled status line. A refusal names
// the board's reason (technician::JogError, or the state).
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "aquaservo/protocol/technician_codec.h"
#include "commands.h"

namespace aquaservo::aquasim {

// Jog frames every 10 ms (the deadman's half link timeout is 25 ms by
// default), then the release; the board stops the axis with the profile's
// deceleration, or at the soft limit by itself.
int board_jog(plant_sim::PilSession& s, const BoardOptions& o) {
  const auto fail = [&] { return board_failed("jog", s.error()); };
  const auto send = [&](float v) {
    protocol::Frame f{};
    protocol::StatusReply st{};
    if (!s.send_frame(protocol::encode(protocol::JogRequest{v})) ||
        !s.await_frame(protocol::Type::kStatus, f, s.reply_timeout_ms()))
      return false;
    if (!protocol::decode(f, st)) return s.refuse("malformed status reply to the jog");
    if (st.status == protocol::Status::kOk) return true;
    return s.refuse(std::string("target refused the jog: ") +
                    (st.status == protocol::Status::kBadValue
                         ? technician::describe(static_cast<technician::JogError>(st.detail))
                         : plant_sim::status_name(st.status)) +
                    " (detail " + std::to_string(st.detail) + ")");
  };
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.jog_seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (!send(static_cast<float>(o.jog_velocity_mps))) return fail();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!send(0.0f)) return fail();
  protocol::DeviceStatus st{};
  const auto settle = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  while (std::chrono::steady_clock::now() < settle) {  // the stop, with the link kept alive
    if (!s.heartbeat(st)) return fail();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  board_print_status("after jog", st);
  return 0;
}

}  // namespace aquaservo::aquasim
