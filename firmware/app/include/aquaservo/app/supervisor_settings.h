// The target's handler of the supervisor-wide settings request
// (protocol/supervisor_settings_codec.h): validated like a monitor
// setting, applied with the ticks masked, refused while the valve is
// driven (Supervisor::configure refuses it then).
#pragma once

#include "aquaservo/protocol/device_messages.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/supervisor_settings_codec.h"
#include "aquaservo/supervisor/monitor_config.h"

namespace aquaservo::app {

/// Checks and applies the settings in f to the loop's supervisor; the
/// status to reply. Main context.
template <class B, class Loop>
protocol::StatusReply take_supervisor_settings(B& board, Loop& loop, const protocol::Frame& f) {
  const protocol::Type t = protocol::kSupervisorSettingsType;
  protocol::SupervisorSettings s{};
  if (!protocol::decode(f, s)) return {t, protocol::Status::kBadFrame, 0};
  const supervisor::SupervisorConfig cfg = protocol::with_settings(loop.supervisor().config(), s);
  const supervisor::SupervisorConfigCheck chk = supervisor::validate(cfg);
  if (chk.error != supervisor::SupervisorConfigError::kOk)
    return {t, protocol::Status::kBadValue, static_cast<std::uint8_t>(chk.error)};
  board.mask_ticks(true);
  const bool ok = loop.supervisor().configure(cfg);  // refused while the valve is driven
  board.mask_ticks(false);
  return {t, ok ? protocol::Status::kOk : protocol::kBadState,
          static_cast<std::uint8_t>(ok ? 0 : static_cast<std::uint8_t>(loop.supervisor().state()))};
}

}  // namespace aquaservo::app
