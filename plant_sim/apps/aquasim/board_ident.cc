// The identification actions of `aquasim board` (docs/commissioning.md,
// "Identify"): ident-start arms the board's experiment at the position the
// board reports, with the firmware's default settings and --ident-seconds
// (the board checks them, ident::check_start, and names the reason of a
// refusal); it runs from the master's next enable and ends in DISABLED.
// ident-abort stops it; ident-status prints where it stands.
#include <cmath>
#include <cstdio>
#include <string>

#include "aquaservo/ident/experiment.h"
#include "commands.h"

namespace aquaservo::aquasim {

namespace {

const char* phase_name(protocol::IdentPhase p) {
  switch (p) {
    case protocol::IdentPhase::kIdle: return "idle";
    case protocol::IdentPhase::kArmed: return "armed (runs from the next enable)";
    case protocol::IdentPhase::kRunning: return "running";
    case protocol::IdentPhase::kDone: return "done";
    case protocol::IdentPhase::kStopped: return "stopped (left its stop window)";
    case protocol::IdentPhase::kAborted: return "aborted";
    case protocol::IdentPhase::kFault: return "stopped by a fault";
  }
  return "?";
}

}  // namespace

int board_ident_action(const std::string& action, plant_sim::PilSession& s, const BoardOptions& o) {
  const auto fail = [&] { return board_failed(action.c_str(), s.error()); };
  if (action == "ident-start") {
    protocol::DeviceStatus st{};
    if (!s.heartbeat(st)) return fail();
    ident::IdentConfig c = o.ident;
    c.hold_m = st.position_m;  // hold where the axis is
    c.duration_ticks = static_cast<std::uint32_t>(std::llround(o.ident_seconds / core::kControlPeriodS));
    if (!s.ident_start({c})) return fail();
    std::printf("identification armed: hold %.6f m, %u ticks, PRBS %.3g V, bias %.3g V x%.3g\n",
                static_cast<double>(c.hold_m), c.duration_ticks, static_cast<double>(c.amplitude_v),
                static_cast<double>(c.bias_v), static_cast<double>(c.bias_level_ratio));
    return 0;
  }
  if (action == "ident-abort") {
    if (!s.ident_abort()) return fail();
    std::printf("identification abort requested\n");
    return 0;
  }
  if (action == "ident-status") {
    protocol::IdentReply r{};
    if (!s.ident_get(r)) return fail();
    std::printf("identification %s: %u of %u ticks", phase_name(r.phase), r.ticks, r.duration_ticks);
    if (r.phase == protocol::IdentPhase::kFault) std::printf(", fault code %u", static_cast<unsigned>(r.fault));
    std::printf("\n");
    return 0;
  }
  return -1;
}

}  // namespace aquaservo::aquasim
