// The target's handler of the plant-side request (protocol/plant_side_codec.h):
// processor-in-the-loop fault injection at the converters and the tick's
// timing, which a PIL run simulates on the host. Only a board that
// provides inject_plant_side() (the QEMU image: no plant of its own)
// accepts it; a real board's read-back and timing stay its own.
#pragma once

#include <cstdint>

#include "aquaservo/protocol/device_messages.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/protocol/plant_side_codec.h"

namespace aquaservo::app {

/// True when board B takes a plant side from the host.
template <class B>
inline constexpr bool kTakesPlantSide =
    requires(B& b, const protocol::PlantSide& p) { b.inject_plant_side(p); };

/// Checks and hands the next tick's plant side to the board; the status
/// to reply. supervised_link: link mode with supervised ticks. Main
/// context; the board applies it at the next tick frame.
template <class B>
protocol::StatusReply take_plant_side(B& board, const protocol::Frame& f, bool supervised_link) {
  const protocol::Type t = protocol::kPlantSideType;
  if constexpr (!kTakesPlantSide<B>) {
    (void)board;
    (void)f;
    (void)supervised_link;
    return {t, protocol::Status::kUnknownType, 0};
  } else {
    protocol::PlantSide p{};
    if (!protocol::decode(f, p)) return {t, protocol::Status::kBadFrame, 0};
    if (p.stall_ns > protocol::kMaxPlantStallNs) return {t, protocol::Status::kBadValue, 0};
    if (!supervised_link) return {t, protocol::kBadState, 0};
    board.inject_plant_side(p);
    return {t, protocol::Status::kOk, 0};
  }
}

}  // namespace aquaservo::app
