// Issue 21, defect 3: the watchdog's timeout over the LSI's whole range
// and the reset cause. Timeout = 4 x (RLR + 1) / f_LSI with RLR 39: at
// 17 kHz 9.412 ms, at 47 kHz 3.404 ms (one LSI count either way). Ticks
// that run keep it from expiring at both ends; a dead loop (the tick
// masked) is reset after exactly the timeout. After a reset, the board
// reports why (RCC_CSR) and the application records it as the first
// fault-history entry.
#include <cstdio>

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/loop/control_loop.h"
#include "check.h"
#include "model_board.h"

using namespace aquaservo;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {

loop::ControlLoop<hal::Stm32f4Backend>* g_loop = nullptr;

void timeout_at(double lsi_hz, double expected_ms) {
  stm32model::Model& m = stm32model::fresh_model();
  m.lsi_hz = lsi_hz;
  hal::Stm32f4Backend board;
  board.init();
  loop::ControlLoop<hal::Stm32f4Backend> loop(board);
  g_loop = &loop;
  stm32model::g_on_tick = [] {
    g_loop->tick(loop::MasterInputs{supervisor::ControlWord::kRequestDisabled, true, false, 0.28f, 0});
  };
  CHECK(board.start_hardware_ticks());
  board.start_watchdog();
  m.advance_s(0.2);  // 200 ticks, each refreshing
  CHECK(!m.watchdog_expired);
  board.mask_ticks(true);  // the loop dies
  for (int i = 0; i < 2000 && !m.watchdog_expired; ++i) m.advance_s(10e-6);
  CHECK(m.watchdog_expired);
  const double got_ms =
      static_cast<double>(m.watchdog_expired_units - m.watchdog_last_reload_units) / stm32model::kUnitsPerSecond * 1e3;
  std::printf("LSI %.0f Hz: watchdog expired %.3f ms after the last refresh (expected %.3f ms); "
              "travel at 0.1 m/s %.2f mm\n", lsi_hz, got_ms, expected_ms, 0.1 * got_ms);
  CHECK(test::near(got_ms, expected_ms, 1e3 * 4.0 / lsi_hz));  // one LSI count of the counter
}

using App = app::FirmwareApp<hal::Stm32f4Backend>;

std::uint8_t first_entry_after(char reset_kind) {
  stm32model::Model& m = stm32model::model();
  if (reset_kind == 'P') stm32model::fresh_model();
  else m.reset(reset_kind);
  static hal::Stm32f4Backend board;
  board = hal::Stm32f4Backend{};
  board.init();
  App app(board);
  const supervisor::FaultHistory& h = app.loop().supervisor().history();
  CHECK(h.size() == 1);
  return static_cast<std::uint8_t>(h.at(0).code);
}

}  // namespace

int main() {
  timeout_at(17000.0, 4.0 * 40 / 17.0);
  timeout_at(47000.0, 4.0 * 40 / 47.0);
  CHECK(first_entry_after('P') == supervisor::kResetPowerOn);
  CHECK(first_entry_after('w') == supervisor::kResetWatchdog);
  CHECK(first_entry_after('b') == supervisor::kResetBrownOut);
  CHECK(first_entry_after('p') == supervisor::kResetOther);
  // A reset after one with the flags removed reports only its own cause.
  CHECK(first_entry_after('p') == supervisor::kResetOther);
  // The host decodes the boot entries (FaultReply), and still refuses an unknown code.
  for (std::uint8_t code : {supervisor::kResetWatchdog, supervisor::kBootBackupClock, std::uint8_t{0x45}}) {
    const protocol::Wire w = protocol::encode(
        protocol::FaultReply{0, 1, 1, static_cast<supervisor::FaultCode>(code), 0, 0.0f});
    protocol::FrameParser p;
    protocol::ParseResult r = protocol::ParseResult::kNeedMore;
    for (std::size_t i = 0; i < w.size; ++i) r = p.push(w.bytes[i]);
    protocol::FaultReply back{};
    CHECK(r == protocol::ParseResult::kFrame);
    CHECK(protocol::decode(p.frame(), back) == (code != 0x45));
  }
  CHECK(stm32model::model().unmodelled_accesses == 0);
  return test::finish("test_stm32f4_watchdog");
}
