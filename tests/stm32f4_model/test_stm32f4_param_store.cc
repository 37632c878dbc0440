// Issue 21, defect 1: a parameter store survives the watchdog. The
// commissioning order - a drive request (which starts the IWDG; it cannot
// be stopped), back to DISABLED, then store - on the STM32 backend and its
// flash driver running on the register model, with the flash at its
// datasheet maximum times (16 KiB erase 0.5 s, word 100 us) and the LSI at
// both ends of its range (17 and 47 kHz). The store must complete with the
// watchdog never expiring, and after a reset the board must boot the
// stored set from flash.
#include <cstdio>

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/hal/param_flash.h"
#include "aquaservo/protocol/param_codec.h"
#include "aquaservo/hal/stm32f4_flash_times.h"
#include "aquaservo/params/record.h"
#include "check.h"
#include "link_host.h"
#include "model_board.h"

using namespace aquaservo;
using App = app::FirmwareApp<hal::Stm32f4Backend, hal::Stm32ParamFlash>;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {

App* g_app = nullptr;

std::uint8_t field_index(const char* key) {
  for (std::uint8_t i = 0; i < params::kFieldCount; ++i)
    if (std::strcmp(params::kFields[i].key, key) == 0) return i;
  return 0xFF;
}

std::optional<protocol::ParamReply> param_reply(const std::optional<protocol::Frame>& f) {
  protocol::ParamReply r{};
  if (!f || !protocol::decode(*f, r)) return std::nullopt;
  return r;
}

void store_survives(double lsi_hz) {
  stm32model::Model& m = stm32model::fresh_model();
  m.lsi_hz = lsi_hz;
  const std::uint8_t kp = field_index("design.kp_v_per_m");
  CHECK(kp != 0xFF);
  {
    static hal::Stm32f4Backend board;
    board = hal::Stm32f4Backend{};
    board.init();
    App app(board);
    g_app = &app;
    stm32model::g_on_tick = [] { g_app->tick(); };
    const hal::AdcScale adc = board.position_scale();
    m.adc_sequence = stm32model::conversions_for(
        static_cast<std::int32_t>((0.28f - adc.offset_m) / adc.metres_per_count), hal::stm32f4::kOversampling);
    app.start();
    CHECK(app.params().source() == params::Source::kDefaults);

    // Drive request (starts the IWDG), then DISABLED again.
    CHECK(stm32model::exchange(m, app, protocol::encode(protocol::Control{supervisor::ControlWord::kRequestActive}), 0.05));
    m.advance_s(0.01);
    CHECK(stm32model::exchange(m, app, protocol::encode(protocol::Control{supervisor::ControlWord::kRequestDisabled}), 0.05));
    m.advance_s(0.01);
    CHECK(!m.watchdog_expired);

    // Stage Kp = 2000 V/m and store.
    auto r = param_reply(stm32model::exchange(m, app, protocol::encode(protocol::ParamSetRequest{kp, 2000.0}), 0.05));
    CHECK(r && r->outcome == protocol::ParamOutcome::kOk);
    const double t0 = m.now_s();
    r = param_reply(stm32model::exchange(
        m, app, protocol::encode(protocol::ParamCommandRequest{protocol::ParamOp::kStore}), 3.0));
    const double took_s = m.now_s() - t0;
    CHECK(r && r->outcome == protocol::ParamOutcome::kOk);
    CHECK(!m.watchdog_expired);
    std::printf("LSI %.0f Hz: store answered after %.3f s, watchdog %s, closest approach to expiry %.3f ms\n",
                lsi_hz, took_s, m.watchdog_expired ? "EXPIRED" : "never expired",
                static_cast<double>(m.watchdog_min_left_units) / stm32model::kUnitsPerSecond * 1e3);
    CHECK(took_s > 0.5 && took_s < 1.0);  // one 16 KiB erase at 0.5 s max, not a 128 KiB one
    // The time the host's "storing" line states (aquasim board params-store)
    // covers the store at the datasheet maxima, the reply's frame included
    // (its 0.5 s erase + 63 words x 100 us, and a few ms of link bytes).
    CHECK(took_s >= hal::stm32f4::store_time_max_s(params::kRecordWords) &&
          took_s <= hal::stm32f4::store_time_max_s(params::kRecordWords) + 0.005);
    m.advance_s(0.01);                   // ticks run again afterwards
    CHECK(!m.watchdog_expired);
  }
  // A reset keeps the flash: the board boots the stored set.
  m.reset('p');
  static hal::Stm32f4Backend board2;
  board2 = hal::Stm32f4Backend{};
  board2.init();
  App app2(board2);
  CHECK(app2.params().source() != params::Source::kDefaults);
  CHECK(app2.params().active().design_kp_v_per_m == 2000.0);
  CHECK(m.unmodelled_accesses == 0);
}

}  // namespace

int main() {
  store_survives(17000.0);
  store_survives(47000.0);
  return test::finish("test_stm32f4_param_store");
}
