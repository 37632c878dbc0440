// The target application's protocol logic (firmware/app) on the host, over
// a board double: what it answers, when the valve may be enabled, when the
// watchdog starts, what a running board refuses, the device states of
// protocol version 2, the link monitor, and the holes closed with it
// (a sample switching a running board to link mode, a sample before the
// configuration leaving the watchdog off, a bench while the valve is
// driven, a silent host leaving the valve on).
#include <cstdint>
#include <cstring>
#include <vector>

#include "aquaservo/app/firmware_app.h"
#include "check.h"

namespace {

using namespace aquaservo;
using protocol::DeviceState;
using protocol::Request;
using protocol::Status;
using protocol::Type;
namespace sb = protocol::status_bits;

// A board with a byte queue for a UART. has_sensors: like the STM32 (own
// tick interrupt), otherwise like the QEMU board (ticks from the link).
struct FakeBoard {
  bool has_sensors = false;
  std::vector<std::uint8_t> rx, tx;
  std::size_t rx_pos = 0;
  hal::SensorSample sample{};
  std::int32_t valve_code = -1;
  bool valve_enabled = true;  // must be driven off by the loop before anything else
  bool hw_ticks = false, watchdog = false, masked = false, link_mode = false;
  int refreshes = 0, services = 0;
  int enabled_without_watchdog = 0;  // valve raised on a sensor board before its watchdog ran
  std::uint32_t clock = 0;
  std::uint32_t due_lag = 0;  // how long ago the running tick was due

  void init() {}
  hal::SensorSample read_sensors() { return sample; }
  void write_valve(std::int32_t c) { valve_code = c; }
  void set_valve_enabled(bool on) {
    if (on && has_sensors && !watchdog) ++enabled_without_watchdog;
    valve_enabled = on;
  }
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
  bool enter_link_mode() {
    hw_ticks = false;
    link_mode = true;
    return true;
  }
  void inject_sample(const hal::SensorSample& s) {
    CHECK(link_mode);
    sample = s;
  }
  void service_watchdog() { ++services; }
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

protocol::DeviceStatus control(FakeBoard& b, App& a, Request r, bool reset = false) {
  protocol::DeviceStatus d{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::ControlWord{r, reset})), d));
  return d;
}

DeviceState state_of(const protocol::DeviceStatus& d) {
  return static_cast<DeviceState>(d.status_word & sb::kStateMask);
}

protocol::Wire empty(Type t) { return protocol::encode_empty(t); }

const std::int32_t kCode0275 = 590558003;  // 0.275 m on the ideal ADC

void legacy_host() {
  FakeBoard b;
  App a(b);
  g_app = &a;
  a.start();
  // A version-1 hello: a version-1 frame back, a hello reply naming version 2.
  const protocol::Wire v1_hello = protocol::reframed(protocol::encode(protocol::Hello{}), 1);
  CHECK(v1_hello.bytes[1] == 1 && v1_hello.size == 6);
  const protocol::Frame f = exchange(b, a, v1_hello);
  CHECK(f.version == protocol::kLegacyVersion);
  protocol::HelloReply h{};
  CHECK(protocol::decode(f, h));
  CHECK(h.protocol_version == 2 && h.dac.max_code == hal::kIdealDac.max_code);
  // A version-1 sample is refused in version 1 and changes nothing.
  const protocol::Frame r = exchange(
      b, a, protocol::reframed(protocol::encode(protocol::Sample{1, {kCode0275, 0, 0, true}}), 1));
  CHECK(r.version == 1);
  const protocol::StatusReply s = status_of(r);
  CHECK(s.status == protocol::kBadVersion && s.detail == 2);
  CHECK(a.timing().read().compute.count == 0 && a.state() == DeviceState::kInit);
}

void link_board() {
  FakeBoard b;
  App a(b);
  g_app = &a;
  a.start();
  CHECK(!b.valve_enabled && b.valve_code == 0);  // the loop's constructor made it safe
  CHECK(a.state() == DeviceState::kInit);

  protocol::HelloReply h{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Hello{})), h));
  CHECK(h.protocol_version == protocol::kVersion && h.timestamp_hz == 16000000);
  CHECK(h.adc.max_code == hal::kIdealAdc.max_code);

  // Samples tick only in link mode, entered by its own request.
  const protocol::Wire s1 = protocol::encode(protocol::Sample{1, {kCode0275, 0, 0, true}});
  protocol::StatusReply s = status_of(exchange(b, a, s1));
  CHECK(s.status == protocol::kBadState && s.detail == static_cast<std::uint8_t>(DeviceState::kInit));
  CHECK(a.timing().read().compute.count == 0 && !b.link_mode);
  CHECK(status_of(exchange(b, a, empty(protocol::device::kLinkMode))).status == Status::kOk);
  CHECK(b.link_mode);

  // A sample before any configuration: valve stays off, fault reported.
  // The tick is timed from the board's due timestamp: 25 counts late.
  b.clock = 1000;
  b.due_lag = 25;
  protocol::CommandReply c{};
  CHECK(protocol::decode(exchange(b, a, s1), c));
  CHECK(c.seq == 1 && c.fault == static_cast<std::uint8_t>(loop::Fault::kNotConfigured));
  CHECK(c.valve_code == 0 && !b.valve_enabled);
  const timing::TimingSnapshot t = a.timing().read();
  CHECK(t.latency.count == 1 && t.latency.min == 25 && t.latency.max == 25);
  CHECK(t.compute.count == 1 && t.period.early.count + t.period.late.count == 0);

  core::ControllerConfig bad{};
  bad.kp_v_per_m = 0.0f;
  s = status_of(exchange(b, a, protocol::encode(bad)));
  CHECK(s.status == Status::kBadConfig && s.detail == static_cast<std::uint8_t>(core::ConfigError::kKp));

  core::ControllerConfig cfg{};  // observer, paper design, setpoint 0.28 m
  s = status_of(exchange(b, a, protocol::encode(cfg)));
  CHECK(s.status == Status::kOk && s.request == Type::kConfig);
  CHECK(!b.watchdog);  // no hardware tick: the host's pace is not the firmware's deadline
  CHECK(a.state() == DeviceState::kDisabled);

  // Configured but DISABLED: the tick holds the valve off at the centre.
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{2, {kCode0275, 0, 0, true}})), c));
  CHECK(c.fault == 0 && c.valve_code == 0 && !b.valve_enabled);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Setpoint{0.3f}))).status == protocol::kBadState);

  // ACTIVE: the first after the configuration follows the configured setpoint.
  protocol::DeviceStatus d = control(b, a, Request::kActive);
  CHECK(state_of(d) == DeviceState::kActive);
  CHECK((d.status_word & sb::kLinkMode) && (d.status_word & sb::kSetpointAck));
  CHECK(d.setpoint_m == 0.28f);
  // 5 mm below the setpoint: Kp e = 12.5 V, saturated to +10 V = max code.
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{3, {kCode0275, 0, 0, true}})), c));
  CHECK(c.fault == 0 && b.valve_enabled);
  CHECK(c.valve_code == hal::kIdealDac.max_code && b.valve_code == c.valve_code);
  CHECK(c.estimate[0] == hal::counts_to_metres(kCode0275, hal::kIdealAdc));
  CHECK(b.refreshes == 2);  // the DISABLED tick and this one met their deadline

  // Observe reads the board's outputs back.
  protocol::ObserveReply o{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Observe{})), o));
  CHECK(o.valve_code == hal::kIdealDac.max_code && o.valve_enabled && o.watchdog_refreshes == 2);

  // While the valve is driven: no bench, no reconfiguration, no link-mode request.
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 100000}))).status ==
        Status::kBusy);
  CHECK(status_of(exchange(b, a, protocol::encode(cfg))).status == Status::kBusy);
  CHECK(status_of(exchange(b, a, empty(protocol::device::kLinkMode))).status == protocol::kBadState);

  // The host goes silent: the link monitor (50 ms = 800000 counts of the
  // 16 MHz timestamp since the last sample) drops the valve at once; no
  // tick is needed for it.
  const std::uint32_t last_heard = b.clock;
  b.clock = last_heard + 799999;
  a.poll();
  CHECK(b.valve_enabled && a.state() == DeviceState::kActive);
  b.clock = last_heard + 800000;
  a.poll();
  CHECK(!b.valve_enabled && b.valve_code == 0);
  s = status_of(exchange(b, a, protocol::encode(protocol::ControlWord{Request::kActive, false})));
  CHECK(s.status == protocol::kBadState && !b.valve_enabled);  // reset first, request lowered
  s = status_of(exchange(b, a, protocol::encode(protocol::ControlWord{Request::kActive, true})));
  CHECK(s.status == protocol::kBadState && s.detail == static_cast<std::uint8_t>(DeviceState::kFaultDisabled));
  d = control(b, a, Request::kDisabled);  // lowered, but no reset: the fault stays
  CHECK(state_of(d) == DeviceState::kFaultDisabled && (d.status_word & sb::kLinkTimeout));
  d = control(b, a, Request::kDisabled, true);
  CHECK(state_of(d) == DeviceState::kDisabled && !(d.status_word & sb::kLinkTimeout));

  // ACTIVE again starts where the axis is: setpoint = the next sample's
  // position, estimate restarted on it, so (K1 = 0) the command is 0 V.
  d = control(b, a, Request::kActive);
  CHECK(state_of(d) == DeviceState::kActive && !(d.status_word & sb::kSetpointAck));
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{4, {kCode0275, 0, 0, true}})), c));
  CHECK(c.valve_code == 0 && b.valve_enabled);
  CHECK(c.estimate[0] == hal::counts_to_metres(kCode0275, hal::kIdealAdc) && c.estimate[1] == 0.0f);
  d = control(b, a, Request::kActive);
  CHECK(d.setpoint_m == hal::counts_to_metres(kCode0275, hal::kIdealAdc));
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Setpoint{0.6f}))).status == Status::kBadValue);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Setpoint{0.276f}))).status == Status::kOk);
  d = control(b, a, Request::kActive);
  CHECK(d.setpoint_m == 0.276f && (d.status_word & sb::kSetpointAck));

  // HOLD from ACTIVE: the next tick holds its own position.
  d = control(b, a, Request::kHold);
  CHECK(state_of(d) == DeviceState::kHold);
  const std::int32_t code0277 = kCode0275 + 4294967;  // 0.277 m
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{5, {code0277, 0, 0, true}})), c));
  d = control(b, a, Request::kHold);
  CHECK(d.setpoint_m == hal::counts_to_metres(code0277, hal::kIdealAdc));
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Setpoint{0.3f}))).status == protocol::kBadState);

  // An out-of-range code latches the fault: valve off, centre code.
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{6, {-5, 0, 0, true}})), c));
  CHECK(c.fault == static_cast<std::uint8_t>(loop::Fault::kPositionRange));
  CHECK(c.valve_code == 0 && !b.valve_enabled);
  d = control(b, a, Request::kDisabled);
  CHECK(state_of(d) == DeviceState::kFaultDisabled && (d.status_word & sb::kLoopFault));
  d = control(b, a, Request::kDisabled, true);  // the cause is checked again on the next tick
  CHECK(state_of(d) == DeviceState::kDisabled);

  // Link monitor configuration and read-back, validated.
  const protocol::MonitorConfig watch{protocol::MonitorId::kLink, protocol::Reaction::kDisable, 0.0f, 200};
  CHECK(status_of(exchange(b, a, protocol::encode(watch))).status == Status::kOk);
  protocol::MonitorConfig back{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::MonitorGet{protocol::MonitorId::kLink})), back, true));
  CHECK(back.debounce_ticks == 200 && back.reaction == protocol::Reaction::kDisable);
  protocol::MonitorConfig too_short = watch;
  too_short.debounce_ticks = 1;
  CHECK(status_of(exchange(b, a, protocol::encode(too_short))).status == Status::kBadValue);
  protocol::MonitorConfig other = watch;
  other.monitor = protocol::MonitorId::kFollowing;
  CHECK(status_of(exchange(b, a, protocol::encode(other))).status == Status::kBadValue);

  // Damaged, unknown and out-of-range requests each get a status.
  protocol::Wire w = protocol::encode(cfg);
  w.bytes[6] ^= 0x40;
  CHECK(status_of(exchange(b, a, w)).status == Status::kBadFrame);
  CHECK(status_of(exchange(b, a, protocol::encode_frame(0x7E, nullptr, 0))).status == Status::kUnknownType);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 0}))).status ==
        Status::kBadValue);
  // In DISABLED the bench runs.
  protocol::BenchReply br{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kMeasured, 50})), br));
  CHECK(br.iterations == 50 && br.estimator == core::Estimator::kMeasured && !b.masked);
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
  CHECK(!b.masked);
  // One sample frame neither switches the running board to link ticks nor
  // lifts the busy guard.
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Sample{9, {kCode0275, 0, 0, false}}))).status ==
        protocol::kBadState);
  CHECK(b.hw_ticks && !b.link_mode);
  CHECK(status_of(exchange(b, a, protocol::encode(core::ControllerConfig{}))).status == Status::kBusy);
  // DISABLED ticks keep the valve off and refresh nothing risky.
  b.sample = {kCode0275, 0, 0, false};
  app::aquaservo_on_tick();
  CHECK(!b.valve_enabled && !b.watchdog);
  // A bench in DISABLED services the watchdog every 64 steps of each batch.
  const int services_before = b.services;
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 130})), br));
  CHECK(b.services - services_before == 3 + 3);  // steps 0, 64, 128 of each batch
  // ACTIVE: the watchdog starts before the valve can first be enabled.
  protocol::DeviceStatus d = control(b, a, Request::kActive);
  CHECK(state_of(d) == DeviceState::kActive && b.watchdog && !b.masked);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 100000}))).status ==
        Status::kBusy);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Setpoint{0.25f}))).status == Status::kOk);
  // A hardware tick (the ADC interrupt's path) drives the valve.
  b.due_lag = 7;
  app::aquaservo_on_tick();
  CHECK(b.valve_enabled && b.valve_code == hal::kIdealDac.min_code);  // 0.25 m < 0.275 m: full reverse
  const timing::TimingSnapshot t = a.timing().read();
  CHECK(t.latency.count == 2 && t.latency.max == 7);  // the hardware ticks were timed too

  // Link monitor on the board's own ticks: the 50th tick since the
  // setpoint (the last frame) takes the reaction.
  int ticks = 1;  // the tick above
  while (b.valve_enabled && ticks < 100) {
    app::aquaservo_on_tick();
    ++ticks;
  }
  CHECK(ticks == 50 && !b.valve_enabled && b.valve_code == 0);
  CHECK(a.state() == DeviceState::kFaultDisabled);

  // Reaction HOLD: the axis holds where the monitor tripped, valve enabled.
  const protocol::MonitorConfig hold{protocol::MonitorId::kLink, protocol::Reaction::kHold, 0.0f, 20};
  CHECK(status_of(exchange(b, a, protocol::encode(hold))).status == Status::kOk);
  CHECK(state_of(control(b, a, Request::kDisabled, true)) == DeviceState::kDisabled);
  CHECK(state_of(control(b, a, Request::kActive)) == DeviceState::kActive);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Setpoint{0.25f}))).status == Status::kOk);
  for (int i = 0; i < 25; ++i) app::aquaservo_on_tick();
  CHECK(a.state() == DeviceState::kFaultHold && b.valve_enabled);
  d = control(b, a, Request::kDisabled);
  CHECK(state_of(d) == DeviceState::kFaultDisabled || state_of(d) == DeviceState::kDisabled);
  CHECK(d.setpoint_m == hal::counts_to_metres(kCode0275, hal::kIdealAdc));  // held where it was
  CHECK(state_of(control(b, a, Request::kDisabled, true)) == DeviceState::kDisabled);

  // Link mode by request from DISABLED: the board's ticks stop, and its
  // physical valve enable is never raised again, though the loop computes.
  CHECK(status_of(exchange(b, a, empty(protocol::device::kLinkMode))).status == Status::kOk);
  CHECK(!b.hw_ticks && b.link_mode);
  CHECK(state_of(control(b, a, Request::kActive)) == DeviceState::kActive);
  protocol::CommandReply c{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{10, {kCode0275, 0, 0, false}})), c));
  CHECK(c.seq == 10 && c.fault == 0 && c.valve_code == b.valve_code && !b.valve_enabled);
  CHECK(b.services > 6);  // the main loop services the watchdog in link mode
  CHECK(b.enabled_without_watchdog == 0);
}

}  // namespace

extern "C" void aquaservo_on_tick() {
  if (g_app != nullptr) g_app->tick();
}

int main() {
  legacy_host();
  link_board();
  sensor_board();
  return aquaservo::test::finish("test_firmware_app");
}
