// Issue 21, defect 1 (link mode): in link mode the main loop is the
// watchdog's only refresher, and a reply it sends can outlast the shortest
// timeout: the hello reply (44 bytes on the wire) takes 3.8 ms at
// 115200 Bd against 3.4 ms at LSI 47 kHz (a timing-bins reply or a trace
// record more). The board reloads the watchdog before every byte it sends
// in link mode, so 200 such requests back to back never let it expire. The watchdog runs (it was started by a
// drive request before link mode, and cannot be stopped).
#include <cstdio>

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/protocol/message_codec.h"
#include "check.h"
#include "link_host.h"
#include "model_board.h"

using namespace aquaservo;
using App = app::FirmwareApp<hal::Stm32f4Backend>;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {
App* g_app = nullptr;
}

int main() {
  stm32model::Model& m = stm32model::fresh_model();
  m.lsi_hz = 47000.0;
  static hal::Stm32f4Backend board;
  board.init();
  static App app(board);
  g_app = &app;
  stm32model::g_on_tick = [] { g_app->tick(); };
  app.start();
  CHECK(stm32model::exchange(m, app, protocol::encode(protocol::Control{supervisor::ControlWord::kRequestActive}), 0.05));
  m.advance_s(0.005);
  CHECK(stm32model::exchange(m, app, protocol::encode(protocol::Control{supervisor::ControlWord::kRequestDisabled}), 0.05));
  m.advance_s(0.005);
  const auto lm = stm32model::exchange(m, app, protocol::encode_empty(protocol::device::kLinkMode), 0.05);
  protocol::StatusReply st{};
  CHECK(lm && protocol::decode(*lm, st) && st.status == protocol::Status::kOk);
  CHECK(!m.watchdog_expired);

  const protocol::Wire req = protocol::encode_empty(protocol::Type::kHello);
  double longest_s = 0.0;
  std::size_t reply_bytes = 0;
  for (int i = 0; i < 200; ++i) {
    const double t0 = m.now_s();
    const auto r = stm32model::exchange(m, app, req, 0.1);
    CHECK(r && r->type == static_cast<std::uint8_t>(protocol::Type::kHelloReply));
    if (r) reply_bytes = r->length;
    longest_s = std::max(longest_s, m.now_s() - t0);
  }
  std::printf("link mode, LSI 47 kHz: 200 hello replies (payload %zu bytes), longest exchange %.2f ms, "
              "watchdog %s, closest approach %.3f ms\n", reply_bytes, longest_s * 1e3,
              m.watchdog_expired ? "EXPIRED" : "never expired",
              static_cast<double>(m.watchdog_min_left_units) / stm32model::kUnitsPerSecond * 1e3);
  CHECK(longest_s > 4.0 * 40 / 47000.0);  // each reply outlasts the shortest timeout
  CHECK(!m.watchdog_expired);
  CHECK(m.unmodelled_accesses == 0);
  return test::finish("test_stm32f4_link_watchdog");
}
