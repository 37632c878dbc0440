// Issue 16, fresh frames only (protocol/frame_sequence.h, app/frame_sequence.h)
// and the state rules that hold for every message:
//  - the codec: a commanding frame gets its number appended and taken off
//    again, a read-only one goes unnumbered; serial-number order wraps;
//  - the target: a duplicate, an older or an out-of-order commanding frame
//    is refused with kStaleFrame, counted (hello reply), and changes
//    nothing (the case: the 0.45 m setpoint tick replayed after
//    the 0.28 m one); an unnumbered one is a malformed frame; a new master
//    continues from the hello reply's last_sequence;
//  - a move (0x30) in a supervised session is refused outside ACTIVE
//    (DISABLED: kBadState, the setpoint unchanged);
//  - a sample frame (0x03) never switches a supervised session to
//    unsupervised ticks.
#include <cstdint>
#include <cstdio>

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/protocol/frame_sequence.h"
#include "check.h"
#include "fake_board.h"

namespace {

using namespace aquaservo;
using State = supervisor::DeviceState;
using App = app::FirmwareApp<test::FakeBoard>;
App* g_app = nullptr;
constexpr std::uint16_t kActive = supervisor::ControlWord::kRequestActive;
constexpr std::uint16_t kDisabled = supervisor::ControlWord::kRequestDisabled;
constexpr std::uint16_t kReset = supervisor::ControlWord::kFaultReset;
const std::int32_t kCode0275 = 590558003;  // 0.275 m on the ideal ADC

protocol::Wire tick(std::uint32_t k, std::uint16_t word, float r_m) {
  return protocol::encode(protocol::Tick{k, {kCode0275, 0, 0, true}, word, true, true, r_m});
}

// Sends w as it is (already numbered) and returns the one reply.
protocol::Frame send_raw(test::FakeBoard& b, App& a, const protocol::Wire& w) {
  b.rx.assign(w.bytes, w.bytes + w.size);
  b.rx_pos = 0;
  b.tx.clear();
  a.poll();
  protocol::FrameParser p;
  protocol::Frame f{};
  int n = 0;
  for (std::uint8_t byte : b.tx)
    if (p.push(byte) == protocol::ParseResult::kFrame) {
      f = p.frame();
      ++n;
    }
  CHECK(n == 1);
  return f;
}

void codec() {
  const protocol::Wire sp = protocol::encode(protocol::Setpoint{0.28f});
  const protocol::Wire n = protocol::with_sequence(sp, 0x01020304u);
  CHECK(n.size == sp.size + 4 && n.bytes[3] == sp.bytes[3] + 4);
  CHECK(n.bytes[4 + 4] == 0x04 && n.bytes[4 + 7] == 0x01);  // little-endian after the payload
  protocol::FrameParser p;
  protocol::Frame f{};
  for (std::size_t i = 0; i < n.size; ++i)
    if (p.push(n.bytes[i]) == protocol::ParseResult::kFrame) f = p.frame();
  std::uint32_t seq = 0;
  CHECK(protocol::take_sequence(f, seq) && seq == 0x01020304u && f.length == 4);
  protocol::Setpoint s{};
  CHECK(protocol::decode(f, s) && s.setpoint_m == 0.28f);
  // Read-only requests are not numbered.
  const protocol::Wire h = protocol::encode(protocol::Hello{});
  CHECK(protocol::with_sequence(h, 7).size == h.size);
  CHECK(!protocol::sequenced(0x01) && !protocol::sequenced(0x06) && !protocol::sequenced(0x14));
  CHECK(protocol::sequenced(0x17) && protocol::sequenced(0x30) && protocol::sequenced(0x11));
  // Serial-number order: wraps at 2^32, half the space ahead is newer.
  CHECK(protocol::newer(1, 0) && !protocol::newer(0, 0) && !protocol::newer(5, 6));
  CHECK(protocol::newer(2, 0xFFFFFFFEu) && !protocol::newer(0xFFFFFFFEu, 2));
}

// A started board in link mode, configured (INIT, DISABLED after a tick).
void link_configured(test::FakeBoard& b, App& a) {
  g_app = &a;
  a.start();
  test::exchange(b, a, protocol::encode_empty(protocol::device::kLinkMode));
  test::exchange(b, a, protocol::encode(core::ControllerConfig{}));
}

void replay() {
  test::FakeBoard b;
  App a(b);
  link_configured(b, a);
  std::uint32_t seq = b.host_sequence;
  for (std::uint32_t k = 0; k < 4; ++k) send_raw(b, a, protocol::with_sequence(tick(k, kActive | (k == 0 ? kReset : 0), 0.28f), ++seq));
  CHECK(a.state() == State::kActive);
  // The 0.45 m tick, then the 0.28 m one: the axis is told 0.28 m.
  const protocol::Wire at045 = protocol::with_sequence(tick(4, kActive, 0.45f), ++seq);
  send_raw(b, a, at045);
  const protocol::Wire at028 = protocol::with_sequence(tick(5, kActive, 0.28f), ++seq);
  send_raw(b, a, at028);
  CHECK(a.master().setpoint_m == 0.28f);
  // Replaying the 0.45 m frame, or the last one, or an older number: refused as stale.
  for (const protocol::Wire* w : {&at045, &at028}) {
    const protocol::Frame f = send_raw(b, a, *w);
    protocol::StatusReply st{};
    CHECK(protocol::decode(f, st) && st.status == protocol::kStaleFrame && st.request == protocol::device::kTick);
    CHECK(a.master().setpoint_m == 0.28f && a.state() == State::kActive);
  }
  // Out of order: seq + 2 then seq + 1.
  send_raw(b, a, protocol::with_sequence(tick(6, kActive, 0.28f), seq + 2));
  protocol::StatusReply st{};
  CHECK(protocol::decode(send_raw(b, a, protocol::with_sequence(protocol::encode(protocol::Setpoint{0.45f}), seq + 1)), st));
  CHECK(st.status == protocol::kStaleFrame && a.master().setpoint_m == 0.28f);
  seq += 2;
  // Unnumbered: a malformed frame, not executed.
  CHECK(protocol::decode(send_raw(b, a, protocol::encode(protocol::Setpoint{0.45f})), st));
  CHECK(st.status == protocol::Status::kBadFrame && a.master().setpoint_m == 0.28f);
  // The hello reply: where the count stands and how many were refused.
  protocol::HelloReply h{};
  CHECK(protocol::decode(send_raw(b, a, protocol::encode(protocol::Hello{})), h));
  std::printf("hello: last_sequence %u (sent %u), stale_frames %u\n", h.last_sequence, seq, h.stale_frames);
  CHECK(h.last_sequence == seq && h.stale_frames == 4);
  // A new master continues from there.
  b.host_sequence = h.last_sequence;
  CHECK(test::exchange(b, a, tick(7, kActive, 0.30f)).type == std::uint8_t(protocol::device::kTickReply));
  CHECK(a.master().setpoint_m == 0.30f);
}

void state_rules() {
  test::FakeBoard b;
  App a(b);
  link_configured(b, a);
  for (std::uint32_t k = 0; k < 3; ++k) test::exchange(b, a, tick(k, kDisabled | (k == 0 ? kReset : 0), 0.28f));
  CHECK(a.state() == State::kDisabled);
  // A move in a supervised session, DISABLED: refused, nothing planned.
  const float before = a.loop().setpoint();
  protocol::StatusReply st = test::status_of(test::exchange(b, a, protocol::encode(protocol::MoveTo{0.45f, motion::default_limits()})));
  CHECK(st.status == protocol::kBadState && a.loop().setpoint() == before);
  // A sample frame: refused, the session stays supervised.
  st = test::status_of(test::exchange(b, a, protocol::encode(protocol::Sample{9, {kCode0275, 0, 0, true}})));
  CHECK(st.status == protocol::kBadState);
  CHECK(test::exchange(b, a, tick(3, kActive, 0.28f)).type == std::uint8_t(protocol::device::kTickReply));
  CHECK(test::exchange(b, a, tick(4, kActive, 0.28f)).type == std::uint8_t(protocol::device::kTickReply));
  CHECK(a.state() == State::kActive);
  // In ACTIVE the move is taken.
  st = test::status_of(test::exchange(b, a, protocol::encode(protocol::MoveTo{0.30f, motion::default_limits()})));
  CHECK(st.status == protocol::Status::kOk && a.master().setpoint_m == 0.30f);
}

}  // namespace

extern "C" void aquaservo_on_tick() {
  if (g_app != nullptr) g_app->tick();
}

int main() {
  codec();
  replay();
  state_rules();
  return aquaservo::test::finish("test_frame_sequence");
}
