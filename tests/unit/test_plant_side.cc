// The PIL group's requests and handlers: the plant side (fault injection,
// protocol/plant_side_codec.h, app/plant_side.h) and the supervisor-wide
// settings (supervisor_settings_codec.h, app/supervisor_settings.h):
// layout and refusals. A board with a plant of its own never takes a plant
// side; a board that takes one gets it only in supervised link mode and
// only within the stall bound; a refused request changes nothing.
#include <cstdint>
#include <limits>

#include "aquaservo/app/plant_side.h"
#include "aquaservo/app/supervisor_settings.h"
#include "aquaservo/supervisor/defaults.h"
#include "aquaservo/supervisor/supervisor.h"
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
struct RealBoard {  // a board with its own converters and clock
  int masked = 0;
  void mask_ticks(bool on) { masked += on ? 1 : -1; }
};
struct FakeLoop {  // the loop's supervisor, in INIT (the valve is not driven)
  supervisor::Supervisor sup{supervisor::default_config(), {1e-9f, 25000}};
  supervisor::Supervisor& supervisor() { return sup; }
};

}  // namespace

int main() {
  // Round trip, the extreme values included; 15-byte frame: header 4, payload 1 + 4 + 4, CRC 2.
  const protocol::PlantSide p{true, INT32_MIN, protocol::kMaxPlantStallNs};
  const protocol::Wire w = protocol::encode(p);
  CHECK(w.size == 4 + 9 + 2);
  protocol::PlantSide q{};
  CHECK(protocol::decode(reparse(w), q));
  CHECK(q.readback_given && q.readback_code == INT32_MIN && q.stall_ns == protocol::kMaxPlantStallNs);

  // The enable read-back flags; a flag bit beyond them, or a wrong length, is malformed.
  CHECK(protocol::decode(reparse(protocol::encode(protocol::PlantSide{false, 5, 0, true, true})), q));
  CHECK(!q.readback_given && q.enable_given && q.enable_readback && q.readback_code == 5);
  // The end-of-stroke switch flags (bits 3, 4).
  protocol::PlantSide sw{};
  sw.end_switch_high = true;
  CHECK(protocol::decode(reparse(protocol::encode(sw)), q));
  CHECK(!q.end_switch_low && q.end_switch_high && !q.readback_given && !q.enable_given);
  sw = {};
  sw.end_switch_low = true;
  CHECK(protocol::decode(reparse(protocol::encode(sw)), q));
  CHECK(q.end_switch_low && !q.end_switch_high);
  protocol::Frame f = reparse(w);
  f.payload[0] = 32;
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
  r = app::take_plant_side(b, reparse(protocol::encode(protocol::PlantSide{false, 0, protocol::kMaxPlantStallNs + 1, false, false})), true);
  CHECK(r.status == protocol::Status::kBadValue && b.taken == 1);
  // Malformed: refused.
  f = reparse(w);
  f.payload[0] = 0x81;
  r = app::take_plant_side(b, f, true);
  CHECK(r.status == protocol::Status::kBadFrame && b.taken == 1);

  // A real board: unknown type, even in supervised link mode.
  RealBoard real;
  CHECK(!app::kTakesPlantSide<RealBoard> && app::kTakesPlantSide<TakingBoard>);
  r = app::take_plant_side(real, reparse(w), true);
  CHECK(r.status == protocol::Status::kUnknownType);
  CHECK(r.request == protocol::kPlantSideType);

  // Supervisor-wide settings: applied with the ticks masked, monitors kept.
  FakeLoop loop;
  supervisor::SupervisorConfig want = supervisor::default_config();
  want.soft_min_m = 0.01f;
  want.soft_max_m = 0.49f;
  want.sensor_noise_m = 2e-6f;
  want.innovation_sigma_m = 3e-5f;
  r = app::take_supervisor_settings(real, loop, reparse(protocol::encode(protocol::settings_of(want))));
  const supervisor::SupervisorConfig& got = loop.sup.config();
  CHECK(r.status == protocol::Status::kOk && real.masked == 0);
  CHECK(got.soft_min_m == 0.01f && got.soft_max_m == 0.49f && got.sensor_noise_m == 2e-6f &&
        got.innovation_sigma_m == 3e-5f && got.innovation_drift == want.innovation_drift);
  CHECK(got.monitors[2].threshold == want.monitors[2].threshold);
  // Refused values leave the configuration as it was.
  protocol::SupervisorSettings bad = protocol::settings_of(want);
  bad.soft_min_m = bad.soft_max_m;
  r = app::take_supervisor_settings(real, loop, reparse(protocol::encode(bad)));
  CHECK(r.status == protocol::Status::kBadValue &&
        r.detail == static_cast<std::uint8_t>(supervisor::SupervisorConfigError::kSoftLimits));
  bad = protocol::settings_of(want);
  bad.innovation_sigma_m = std::numeric_limits<float>::quiet_NaN();
  r = app::take_supervisor_settings(real, loop, reparse(protocol::encode(bad)));
  CHECK(r.status == protocol::Status::kBadValue &&
        r.detail == static_cast<std::uint8_t>(supervisor::SupervisorConfigError::kInnovationScale));
  f = reparse(protocol::encode(bad));
  f.length = 20;
  CHECK(app::take_supervisor_settings(real, loop, f).status == protocol::Status::kBadFrame);
  CHECK(loop.sup.config().soft_min_m == 0.01f && loop.sup.config().innovation_sigma_m == 3e-5f);
  return test::finish("test_plant_side");
}
