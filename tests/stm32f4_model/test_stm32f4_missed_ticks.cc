// Issue 21, defect 4: late and missed ticks are seen on the board. The
// tick handler is delayed (a higher-priority interrupt, a masked section)
// by a chosen time d after its transfer completes. Then:
//  - latency (tick_due_timestamp() to the handler) is d + the acquisition
//    time, for d up to 10 periods (a counter that cannot wrap in a tick);
//  - a handler that finds k more completed sequences than it serves
//    reports k - 1 missed ticks (missed_ticks(), the supervisor's
//    missed_in_row): a delay of 1.5 periods is one missed tick, every time;
//  - a late handler reads a complete sequence, never one the next
//    sequence is overwriting (double-buffered DMA): every sequence here
//    has all its conversions at one value, alternating between sequences;
//  - through the application, three missed in a row trip the
//    missed-tick monitor (threshold 3, FAULT_DISABLED).
#include <cmath>
#include <cstdio>
#include <random>

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/loop/control_loop.h"
#include "check.h"
#include "link_host.h"
#include "model_board.h"

using namespace aquaservo;

extern "C" void aquaservo::hal::aquaservo_on_tick() { aquaservo_on_tick_model(); }

namespace {

hal::Stm32f4Backend* g_board = nullptr;
std::uint32_t g_latency = 0, g_missed = 0;
std::int32_t g_code = 0;
std::uint64_t g_ticks = 0;

constexpr std::uint16_t kCodeA = 1000, kCodeB = 3000;  // per conversion, alternating sequences

void on_tick() {
  g_latency = g_board->timestamp() - g_board->tick_due_timestamp();
  g_missed = g_board->missed_ticks();
  g_code = g_board->read_sensors().position_code;
  ++g_ticks;
}

}  // namespace

int main() {
  stm32model::Model& m = stm32model::fresh_model();
  m.adc_source = [](std::uint64_t n, int) { return n % 2 ? kCodeB : kCodeA; };
  hal::Stm32f4Backend board;
  board.init();
  g_board = &board;
  stm32model::g_on_tick = on_tick;
  CHECK(board.start_hardware_ticks());
  for (int i = 0; i < 5; ++i) CHECK(stm32model::run_one_tick(m));
  const double core_hz = board.timestamp_hz();
  const double period_s = 1.0 / hal::kTicksPerSecond;
  const double acq_s = hal::stm32f4::kAnalogAcquisitionNs * 1e-9;
  const std::int32_t n = hal::stm32f4::kOversampling;

  // On time: no miss, latency = the acquisition (plus a few accesses).
  CHECK(g_missed == 0);
  CHECK(test::near(g_latency / core_hz, acq_s, 5e-6));

  // 1.5 periods late, 1000 times.
  int counted = 0;
  for (int i = 0; i < 1000; ++i) {
    m.entry_delay_units[hal::stm32f4::kPositionIrq] = static_cast<std::uint64_t>(1.5 * period_s * stm32model::kUnitsPerSecond);
    CHECK(stm32model::run_one_tick(m));
    if (g_missed == 1) ++counted;
    CHECK(test::near(g_latency / core_hz, 1.5 * period_s + acq_s, 5e-6));
    CHECK(g_code == n * kCodeA || g_code == n * kCodeB);
    CHECK(stm32model::run_one_tick(m));  // the next one is on time again
    CHECK(g_missed == 0);
  }
  std::printf("1.5-period delay: counted as 1 missed tick %d / 1000 times\n", counted);
  CHECK(counted == 1000);

  // Any delay up to 10.5 periods: latency exact, misses = the periods
  // whose sequences completed unserved, and never a torn buffer.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> delay(0.0, 10.5);
  double worst_error_s = 0.0;
  int torn = 0;
  for (int i = 0; i < 2000; ++i) {
    // Not within 1 % of a whole period: there the next sequence completes
    // within microseconds of the handler, which may then count it or not.
    const double periods = delay(rng);
    if (periods - std::floor(periods) < 0.01 || periods - std::floor(periods) > 0.99) continue;
    const double d = periods * period_s;
    m.entry_delay_units[hal::stm32f4::kPositionIrq] = static_cast<std::uint64_t>(d * stm32model::kUnitsPerSecond);
    CHECK(stm32model::run_one_tick(m));
    const double err = g_latency / core_hz - (d + acq_s);
    worst_error_s = std::max(worst_error_s, std::abs(err));
    CHECK(g_missed == static_cast<std::uint32_t>(d / period_s));
    if (g_code != n * kCodeA && g_code != n * kCodeB) ++torn;
    CHECK(stm32model::run_one_tick(m));
  }
  std::printf("delays 0..10.5 periods: worst latency error %.2f us, %d torn buffers\n", worst_error_s * 1e6, torn);
  CHECK(worst_error_s < 5e-6);  // the handler's own register accesses before it reads the time
  CHECK(torn == 0);
  CHECK(m.unmodelled_accesses == 0);

  // Through the application: a handler 3.5 periods late is 3 missed in a
  // row: the missed-tick monitor trips, and timing() counts them.
  {
    stm32model::Model& m2 = stm32model::fresh_model();
    m2.adc_source = nullptr;
    static hal::Stm32f4Backend b2;
    b2 = hal::Stm32f4Backend{};
    b2.init();
    static app::FirmwareApp<hal::Stm32f4Backend> app(b2);
    const hal::AdcScale adc = b2.position_scale();
    m2.adc_sequence = stm32model::conversions_for(
        static_cast<std::int32_t>((0.28f - adc.offset_m) / adc.metres_per_count), n);
    stm32model::g_on_tick = [] { app.tick(); };
    app.start();
    m2.advance_s(0.01);
    // Configured and DISABLED: the monitors run.
    const auto reply = stm32model::exchange(m2, app, protocol::encode(core::ControllerConfig{}), 0.05);
    protocol::StatusReply st{};
    CHECK(reply && protocol::decode(*reply, st) && st.status == protocol::Status::kOk);
    m2.advance_s(0.01);
    CHECK(app.loop().supervisor().history().size() == 1);  // the reset cause only
    m2.entry_delay_units[hal::stm32f4::kPositionIrq] = static_cast<std::uint64_t>(3.5 * period_s * stm32model::kUnitsPerSecond);
    m2.advance_s(0.01);
    const supervisor::FaultHistory& h = app.loop().supervisor().history();
    CHECK(h.size() == 2 && h.at(0).code == supervisor::FaultCode::kMissedTicks);
    CHECK(h.size() == 2 && h.at(0).value == 3.0f);
    CHECK(app.timing().read().missed == 3);
  }
  return test::finish("test_stm32f4_missed_ticks");
}
