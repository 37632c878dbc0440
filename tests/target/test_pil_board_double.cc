// --serial against a board with converters of its own: the target
// application (firmware/app) runs on the host over a pty with the STM32F407
// board's scalings (4-20 mA position input, DAC through the +/-10 V
// amplifier), and run_pil() must sample the plant into that board's codes.
// Needs no QEMU: the pty and the link code are the ones a bench board uses.
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/hal/stm32f4_scaling.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "check.h"
#include "raw_pty.h"

namespace {

using namespace aquaservo;

// Link-only board with the STM32F407 converters, serving a pty master.
struct PtyBoard {
  int fd = -1;
  std::atomic<bool>* stop = nullptr;
  hal::SensorSample sample{};
  std::vector<std::int32_t> codes_seen;

  void init() {}
  hal::SensorSample read_sensors() { return sample; }
  std::int32_t valve_code = 0;
  bool valve_enabled = false;
  std::uint32_t refreshes = 0;
  void write_valve(std::int32_t c) { valve_code = c; }
  void set_valve_enabled(bool on) { valve_enabled = on; }
  void refresh_watchdog() { ++refreshes; }
  hal::Tick now_ticks() const { return 0; }
  std::uint32_t timestamp() const { return 0; }
  std::uint32_t timestamp_hz() const { return 16000000; }
  hal::AdcScale position_scale() const { return hal::stm32f4::kPositionAdc; }
  hal::DacScale valve_scale() const { return hal::stm32f4::kValveDac; }
  bool serial_read(std::uint8_t& b) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0 || (p.revents & POLLIN) == 0) return false;
    return ::read(fd, &b, 1) == 1;
  }
  void serial_write(const std::uint8_t* d, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd, d, n);
      if (w <= 0) return;
      d += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  bool enter_link_mode() { return true; }
  void service_watchdog() {}
  void inject_sample(const hal::SensorSample& s) {
    sample = s;
    codes_seen.push_back(s.position_code);
  }
  bool start_hardware_ticks() { return false; }
  void mask_ticks(bool) {}
  void start_watchdog() {}
  std::uint32_t tick_due_timestamp() const { return timestamp(); }
  protocol::ObserveReply valve_readback() const { return {valve_code, valve_enabled, refreshes}; }
  protocol::BoardId board_id() const { return protocol::BoardId::kStm32f407; }
};

app::FirmwareApp<PtyBoard>* g_app = nullptr;

}  // namespace

extern "C" void aquaservo_on_tick() {
  if (g_app != nullptr) g_app->tick();
}

int main() {
  test::RawPty pty;
  const int master = pty.master;
  const char* name = pty.name;

  std::atomic<bool> stop{false};
  PtyBoard board;
  board.fd = master;
  app::FirmwareApp<PtyBoard> app(board);
  g_app = &app;
  app.start();
  std::thread target([&] {
    while (!stop) app.poll();
  });

  plant_sim::RunSpec spec;  // short step, observer, default design
  const plant_sim::PilResult r =
      plant_sim::run_pil(spec, plant_sim::PilLink{plant_sim::PilLink::Kind::kSerial, name});
  stop = true;
  target.join();
  if (!r.ok) std::fprintf(stderr, "%s\n", r.error.c_str());
  CHECK(r.ok);
  CHECK(r.trace.rows.size() == 601);
  CHECK(board.codes_seen.size() == r.trace.rows.size());
  // Every link tick went through the loop's timing records.
  CHECK(app.timing().read().latency.count == board.codes_seen.size());

  const hal::AdcScale& adc = hal::stm32f4::kPositionAdc;
  const hal::DacScale& dac = hal::stm32f4::kValveDac;
  std::size_t wrong_codes = 0;
  for (std::size_t k = 0; k < r.trace.rows.size() && k < board.codes_seen.size(); ++k) {
    const auto& row = r.trace.rows[k];
    // The board got the nearest code of its own converter for x1(t_k).
    const double expected = std::nearbyint((row.x[0] - adc.offset_m) / adc.metres_per_count);
    if (board.codes_seen[k] != static_cast<std::int32_t>(expected)) ++wrong_codes;
    CHECK(row.valve_code >= dac.min_code && row.valve_code <= dac.max_code);
    CHECK(row.u_v == hal::counts_to_volts(row.valve_code, dac));
  }
  CHECK(wrong_codes == 0);
  // 0.275 m = (0.275 + 0.125) m / 1.67887e-4 m = code 2382.55 -> 2383,
  // inside the live-zero band [707, 3815], so no fault.
  CHECK(board.codes_seen.front() == 2383);
  // 5 mm x 2500 V/m saturates at +10 V: 2048 + 1800 clamps to code 3847,
  // which the amplifier turns into 1799 / 179.95 = 9.9972 V.
  CHECK(r.trace.rows.front().valve_code == 3847);
  CHECK_NEAR(r.trace.rows.front().u_v, 1799.0 / 179.95, 1e-6);
  // With 0.17 mm quantisation the loop still ends within two codes of r.
  const double final_error = 0.28 - r.trace.rows.back().x[0];
  std::printf("STM32 converters over a pty: final error %.3e m (%.2f codes), first code %d\n",
              final_error, final_error / adc.metres_per_count, board.codes_seen.front());
  CHECK(std::fabs(final_error) < 2.0 * adc.metres_per_count);
  return aquaservo::test::finish("test_pil_board_double");
}
