// The plant-side request (PIL fault injection, protocol/plant_side_codec.h)
// and its handler (app/plant_side.h): layout and refusals. A board with a
// plant of its own never takes one; a board that takes one gets it only in
// supervised link mode and only within the stall bound; a refused request
// hands the board nothing.
#include <cstdint>

#include "aquaservo/app/plant_side.h"
#include "aquaservo/protocol/frame.h"
#include "check.h"

using namespace aquaservo;

namespace {

// Parses w back into a frame, as the target's parser does.
protocol::Frame reparse(const protocol::Wire& w) {
  protocol::FrameParser p;
  for (std::size_t i = 0; i < w.size; ++i)
    if (p.push(w.bytes[i]) == protocol::ParseResult::kFrame) return p.frame();
  CHECK(false);
  return {};
}

struct TakingBoard {
  int taken = 0;
  protocol::PlantSide last{};
  void inject_plant_side(const protocol::PlantSide& p) {
    ++taken;
    last = p;
  }
};
struct RealBoard {};  // a board with its own converters and clock

}  // namespace

int main() {
  // Round trip, the extreme values included; 10-byte frame: 1 + 4 + 4 payload.
  const protocol::PlantSide p{true, INT32_MIN, protocol::kMaxPlantStallNs};
  const protocol::Wire w = protocol::encode(p);
  CHECK(w.size == 4 + 9 + 2);
  protocol::PlantSide q{};
  CHECK(protocol::decode(reparse(w), q));
  CHECK(q.readback_given && q.readback_code == INT32_MIN && q.stall_ns == protocol::kMaxPlantStallNs);

  // A flag byte other than 0/1, or a wrong length, is malformed.
  protocol::Frame f = reparse(w);
  f.payload[0] = 2;
  CHECK(!protocol::decode(f, q));
  f = reparse(w);
  f.length = 8;
  CHECK(!protocol::decode(f, q));

  TakingBoard b;
  // Outside supervised link mode: refused, nothing taken.
  protocol::StatusReply r = app::take_plant_side(b, reparse(w), false);
  CHECK(r.status == protocol::kBadState && b.taken == 0);
  // In it: taken.
  r = app::take_plant_side(b, reparse(w), true);
  CHECK(r.status == protocol::Status::kOk && b.taken == 1 && b.last.readback_code == INT32_MIN);
  // One ns above the bound (0.1 s): refused, nothing taken.
  r = app::take_plant_side(b, reparse(protocol::encode(protocol::PlantSide{false, 0, protocol::kMaxPlantStallNs + 1})), true);
  CHECK(r.status == protocol::Status::kBadValue && b.taken == 1);
  // Malformed: refused.
  f = reparse(w);
  f.payload[0] = 7;
  r = app::take_plant_side(b, f, true);
  CHECK(r.status == protocol::Status::kBadFrame && b.taken == 1);

  // A real board: unknown type, even in supervised link mode.
  RealBoard real;
  CHECK(!app::kTakesPlantSide<RealBoard> && app::kTakesPlantSide<TakingBoard>);
  r = app::take_plant_side(real, reparse(w), true);
  CHECK(r.status == protocol::Status::kUnknownType);
  CHECK(r.request == protocol::kPlantSideType);
  return test::finish("test_plant_side");
}
