// The target application's protocol logic (firmware/app) on the host, over
// a board double: what it answers, when the valve may be enabled, when the
// watchdog starts, and what a running board refuses.
#include <cstdint>
#include <cstring>
#include <vector>

#include "aquaservo/app/firmware_app.h"
#include "check.h"

namespace {

using namespace aquaservo;
using protocol::Status;
using protocol::Type;

// A board with a byte queue for a UART. has_sensors: like the STM32 (own
// tick interrupt), otherwise like the QEMU board (ticks from the link).
struct FakeBoard {
  bool has_sensors = false;
  std::vector<std::uint8_t> rx, tx;
  std::size_t rx_pos = 0;
  hal::SensorSample sample{};
  std::int32_t valve_code = -1;
  bool valve_enabled = true;  // must be driven off by the loop before anything else
  bool hw_ticks = false, watchdog = false, masked = false;
  int refreshes = 0;
  std::uint32_t clock = 0;
  std::uint32_t due_lag = 0;  // how long ago the running tick was due

  void init() {}
  hal::SensorSample read_sensors() { return sample; }
  void write_valve(std::int32_t c) { valve_code = c; }
  void set_valve_enabled(bool on) { valve_enabled = on; }
  void refresh_watchdog() { ++refreshes; }
  hal::Tick now_ticks() const { return 0; }
  std::uint32_t timestamp() const { return clock; }
  std::uint32_t timestamp_hz() const { return 16000000; }
  hal::AdcScale position_scale() const { return hal::kIdealAdc; }
  hal::DacScale valve_scale() const { return hal::kIdealDac; }
  bool serial_read(std::uint8_t& b) {
    if (rx_pos == rx.size()) return false;
    b = rx[rx_pos++];
    return true;
  }
  void serial_write(const std::uint8_t* d, std::size_t n) { tx.insert(tx.end(), d, d + n); }
  void inject_sample(const hal::SensorSample& s) {
    sample = s;
    hw_ticks = false;
  }
  bool start_hardware_ticks() { return hw_ticks = has_sensors; }
  void mask_ticks(bool m) { masked = m; }
  void start_watchdog() { watchdog = true; }
  std::uint32_t tick_due_timestamp() const { return clock - due_lag; }
  protocol::ObserveReply valve_readback() const {
    return {valve_code, valve_enabled, static_cast<std::uint32_t>(refreshes)};
  }
  protocol::BoardId board_id() const { return protocol::BoardId::kStm32f407; }
};
static_assert(app::Board<FakeBoard>);

using App = app::FirmwareApp<FakeBoard>;
App* g_app = nullptr;

// Sends one wire to the app and returns the single reply frame.
protocol::Frame exchange(FakeBoard& b, App& a, const protocol::Wire& w) {
  b.rx.assign(w.bytes, w.bytes + w.size);
  b.rx_pos = 0;
  b.tx.clear();
  a.poll();
  protocol::FrameParser p;
  int frames = 0;
  protocol::Frame f{};
  for (std::uint8_t byte : b.tx)
    if (p.push(byte) == protocol::ParseResult::kFrame) {
      f = p.frame();
      ++frames;
    }
  CHECK(frames == 1);
  return f;
}

protocol::StatusReply status_of(const protocol::Frame& f) {
  protocol::StatusReply s{};
  CHECK(protocol::decode(f, s));
  return s;
}

const std::int32_t kCode0275 = 590558003;  // 0.275 m on the ideal ADC

void link_board() {
  FakeBoard b;
  App a(b);
  g_app = &a;
  a.start();
  CHECK(!b.valve_enabled && b.valve_code == 0);  // the loop's constructor made it safe

  protocol::HelloReply h{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Hello{})), h));
  CHECK(h.protocol_version == protocol::kVersion && h.timestamp_hz == 16000000);
  CHECK(h.adc.max_code == hal::kIdealAdc.max_code);

  // A sample before any configuration: valve stays off, fault reported.
  // The tick is timed from the board's due timestamp: 25 counts late.
  CHECK(a.timing().read().latency.count == 0);
  b.clock = 1000;
  b.due_lag = 25;
  protocol::CommandReply c{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{1, {kCode0275, 0, 0, true}})), c));
  CHECK(c.seq == 1 && c.fault == static_cast<std::uint8_t>(loop::Fault::kNotConfigured));
  CHECK(c.valve_code == 0 && !b.valve_enabled);
  const timing::TimingSnapshot t = a.timing().read();
  CHECK(t.latency.count == 1 && t.latency.min == 25 && t.latency.max == 25);
  CHECK(t.compute.count == 1 && t.period.early.count + t.period.late.count == 0);

  core::ControllerConfig bad{};
  bad.kp_v_per_m = 0.0f;
  protocol::StatusReply s = status_of(exchange(b, a, protocol::encode(bad)));
  CHECK(s.status == Status::kBadConfig && s.detail == static_cast<std::uint8_t>(core::ConfigError::kKp));

  core::ControllerConfig cfg{};  // observer, paper design, setpoint 0.28 m
  s = status_of(exchange(b, a, protocol::encode(cfg)));
  CHECK(s.status == Status::kOk && s.request == Type::kConfig);
  CHECK(!b.watchdog);  // no hardware tick: the host's pace is not the firmware's deadline

  // 5 mm below the setpoint: Kp e = 12.5 V, saturated to +10 V = max code.
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{2, {kCode0275, 0, 0, true}})), c));
  CHECK(c.fault == 0 && b.valve_enabled);
  CHECK(c.valve_code == hal::kIdealDac.max_code && b.valve_code == c.valve_code);
  CHECK(c.estimate[0] == hal::counts_to_metres(kCode0275, hal::kIdealAdc));
  CHECK(b.refreshes == 1);

  // Observe reads the board's outputs back.
  protocol::ObserveReply o{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Observe{})), o));
  CHECK(o.valve_code == hal::kIdealDac.max_code && o.valve_enabled && o.watchdog_refreshes == 1);

  // An out-of-range code latches the fault: valve off, centre code.
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{3, {-5, 0, 0, true}})), c));
  CHECK(c.fault == static_cast<std::uint8_t>(loop::Fault::kPositionRange));
  CHECK(c.valve_code == 0 && !b.valve_enabled);

  // Damaged, unknown and out-of-range requests each get a status.
  protocol::Wire w = protocol::encode(cfg);
  w.bytes[6] ^= 0x40;
  CHECK(status_of(exchange(b, a, w)).status == Status::kBadFrame);
  CHECK(status_of(exchange(b, a, protocol::encode_frame(0x7E, nullptr, 0))).status == Status::kUnknownType);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Setpoint{0.6f}))).status == Status::kBadValue);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 0}))).status ==
        Status::kBadValue);
  protocol::BenchReply br{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kMeasured, 50})), br));
  CHECK(br.iterations == 50 && br.estimator == core::Estimator::kMeasured && !b.masked);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::BenchMotion{{core::Estimator::kObserver, 50}})), br));
  CHECK(br.iterations == 50 && !b.masked);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::BenchMotion{{core::Estimator::kObserver, 0}}))).status ==
        Status::kBadValue);

  // Move-to: validated on the target (stroke, limit ranges), then the
  // loop follows the profile: the first tick's command is the feedforward
  // of the first reference state, far below the step's saturated 10 V.
  const motion::Limits lim = motion::default_limits();
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::MoveTo{0.6f, lim}))).status == Status::kBadValue);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::MoveTo{0.28f, {lim.velocity_mps, 0.0f, lim.jerk_mps3}})))
            .status == Status::kBadValue);
  CHECK(status_of(exchange(b, a, protocol::encode(cfg))).status == Status::kOk);  // clears the fault
  cfg.setpoint_m = hal::counts_to_metres(kCode0275, hal::kIdealAdc);
  CHECK(status_of(exchange(b, a, protocol::encode(cfg))).status == Status::kOk);  // at rest at 0.275 m
  s = status_of(exchange(b, a, protocol::encode(protocol::MoveTo{0.28f, lim})));
  CHECK(s.status == Status::kOk && s.request == protocol::kMoveToType && !b.masked);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{4, {kCode0275, 0, 0, true}})), c));
  // Tick 1 of the plan: j = 1620 m/s^3 for 1 ms; the tick-averaged
  // feedforward is 1620 (1/324 + 0.1e-3/1.8 + 1e-6/0.06) = 5.09 V (+ the
  // feedback on the 0.27 um reference offset, 0.7 mV).
  const double u = hal::counts_to_volts(c.valve_code, hal::kIdealDac);
  std::printf("first profiled tick: fault %u, %.4f V\n", unsigned(c.fault), u);
  CHECK(c.fault == 0 && u > 4.9 && u < 5.3);
}

void sensor_board() {
  FakeBoard b;
  b.has_sensors = true;
  App a(b);
  g_app = &a;
  a.start();
  CHECK(b.hw_ticks);
  // Not configured yet: the bench may run (valve off).
  protocol::BenchReply br{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 10})), br));
  CHECK(status_of(exchange(b, a, protocol::encode(core::ControllerConfig{}))).status == Status::kOk);
  CHECK(b.watchdog && !b.masked);  // started by the first accepted configuration
  // While the board runs its own loop: no reconfiguration, no bench.
  CHECK(status_of(exchange(b, a, protocol::encode(core::ControllerConfig{}))).status == Status::kBusy);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 10}))).status ==
        Status::kBusy);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Setpoint{0.25f}))).status == Status::kOk);
  // A hardware tick (the ADC interrupt's path) drives the valve.
  b.sample = {kCode0275, 0, 0, false};
  b.due_lag = 7;
  app::aquaservo_on_tick();
  CHECK(b.valve_enabled && b.valve_code == hal::kIdealDac.min_code);  // 0.25 m < 0.275 m: full reverse
  const timing::TimingSnapshot t = a.timing().read();
  CHECK(t.latency.count == 1 && t.latency.max == 7);  // the hardware tick was timed too
  // A link sample switches the board to processor-in-the-loop ticks.
  protocol::CommandReply c{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{9, {kCode0275, 0, 0, false}})), c));
  CHECK(!b.hw_ticks && c.seq == 9 && c.fault == 0);
}

}  // namespace

extern "C" void aquaservo_on_tick() {
  if (g_app != nullptr) g_app->tick();
}

int main() {
  link_board();
  sensor_board();
  return aquaservo::test::finish("test_firmware_app");
}
