// The target application's protocol logic (firmware/app) on the host, over
// a board double: what it answers, when the valve may be enabled, when the
// watchdog starts, what a running board refuses, the device states of
// protocol version 2, the link monitor, and the holes closed with it
// (a sample switching a running board to link mode, a sample before the
// configuration leaving the watchdog off, a bench while the valve is
// driven, a silent host leaving the valve on).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "aquaservo/app/firmware_app.h"
#include "check.h"
#include "fake_board.h"

namespace {

using namespace aquaservo;
using protocol::Status;
using protocol::Type;

using test::FakeBoard;

using App = app::FirmwareApp<FakeBoard>;
App* g_app = nullptr;

using test::exchange;
using test::status_of;

namespace cw = supervisor;
using State = supervisor::DeviceState;
constexpr std::uint16_t kActive = supervisor::ControlWord::kRequestActive;
constexpr std::uint16_t kDisabled = supervisor::ControlWord::kRequestDisabled;
constexpr std::uint16_t kReset = supervisor::ControlWord::kFaultReset;

protocol::DeviceStatus control(FakeBoard& b, App& a, std::uint16_t word) {
  protocol::DeviceStatus d{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Control{word})), d));
  return d;
}

State state_of(std::uint16_t status_word) {
  return static_cast<State>(status_word & supervisor::StatusWord::kStateMask);
}

protocol::Wire empty(Type t) { return protocol::encode_empty(t); }

const std::int32_t kCode0275 = 590558003;  // 0.275 m on the ideal ADC

protocol::TickReply tick_frame(FakeBoard& b, App& a, std::uint32_t seq, std::int32_t code,
                               std::uint16_t word, bool talking = true, float r_m = 0.28f) {
  protocol::TickReply t{};
  CHECK(protocol::decode(
      exchange(b, a, protocol::encode(protocol::Tick{seq, {code, 0, 0, true}, word, talking, talking, r_m})),
      t));
  return t;
}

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
  CHECK(a.timing().read().compute.count == 0 && a.state() == State::kInit);
}

// The QEMU board's way: link mode, supervised tick frames.
void link_board() {
  FakeBoard b;
  App a(b);
  g_app = &a;
  a.start();
  CHECK(!b.valve_enabled && b.valve_code == 0);  // the loop's constructor made it safe
  CHECK(a.state() == State::kInit);

  protocol::HelloReply h{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Hello{})), h));
  CHECK(h.protocol_version == protocol::kVersion && h.timestamp_hz == 16000000);

  // Ticks come from the link only in link mode, entered by its own request.
  const protocol::Wire t1 = protocol::encode(protocol::Tick{1, {kCode0275, 0, 0, true}, kActive, true, true, 0.28f});
  protocol::StatusReply s = status_of(exchange(b, a, t1));
  CHECK(s.status == protocol::kBadState && s.detail == static_cast<std::uint8_t>(State::kInit));
  s = status_of(exchange(b, a, protocol::encode(protocol::Sample{1, {kCode0275, 0, 0, true}})));
  CHECK(s.status == protocol::kBadState);
  CHECK(a.timing().read().compute.count == 0 && !b.link_mode);
  CHECK(status_of(exchange(b, a, empty(protocol::device::kLinkMode))).status == Status::kOk);
  CHECK(b.link_mode);

  // Before the configuration the supervisor stays in INIT: valve off.
  b.clock = 1000;
  b.due_lag = 25;
  protocol::TickReply t = tick_frame(b, a, 1, kCode0275, kActive);
  CHECK(t.seq == 1 && state_of(t.status_word) == State::kInit && !t.valve_enabled);
  CHECK(t.valve_code == 0 && !b.valve_enabled && (t.status_word & protocol::kStatusLinkMode));
  const timing::TimingSnapshot ts = a.timing().read();
  CHECK(ts.latency.count == 1 && ts.latency.min == 25 && ts.latency.max == 25);

  core::ControllerConfig bad{};
  bad.kp_v_per_m = 0.0f;
  s = status_of(exchange(b, a, protocol::encode(bad)));
  CHECK(s.status == Status::kBadConfig && s.detail == static_cast<std::uint8_t>(core::ConfigError::kKp));
  core::ControllerConfig cfg{};  // observer, paper design, setpoint 0.28 m
  CHECK(status_of(exchange(b, a, protocol::encode(cfg))).status == Status::kOk);
  CHECK(!b.watchdog);  // no hardware tick: the host's pace is not the firmware's deadline

  // INIT -> DISABLED -> HOLD -> ACTIVE, one tick each; then the setpoint.
  t = tick_frame(b, a, 2, kCode0275, kActive);
  CHECK(state_of(t.status_word) == State::kDisabled && !b.valve_enabled && t.valve_code == 0);
  t = tick_frame(b, a, 3, kCode0275, kActive);
  CHECK(state_of(t.status_word) == State::kHold && b.valve_enabled);
  t = tick_frame(b, a, 4, kCode0275, kActive);
  CHECK(state_of(t.status_word) == State::kActive && t.setpoint_m == 0.28f);
  CHECK((t.status_word & supervisor::StatusWord::kSetpointAck) != 0);
  CHECK(t.valve_enabled && t.valve_code > hal::kIdealDac.zero_code && b.valve_code == t.valve_code);
  CHECK(t.valve_code == hal::kIdealDac.max_code);  // the paper's law: 5 mm x 2500 V/m, saturated

  // Supervised move-to (ACTIVE): while the supervisor drives on its target
  // the loop follows the profile, far from saturation; a tick on another
  // setpoint ends it (the paper's law again: 5 mm below, saturated low).
  const motion::Limits lim = motion::default_limits();
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::MoveTo{0.7f, lim}))).status == Status::kBadValue);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::MoveTo{0.28f, lim}))).status == Status::kOk);
  t = tick_frame(b, a, 5, kCode0275, kActive, true, 0.28f);
  const double u_move = hal::counts_to_volts(t.valve_code, hal::kIdealDac);
  std::printf("supervised move-to, first tick: %.3f V\n", u_move);
  // 5.09 V of feedforward plus the feedback on the observer's state after
  // two saturated ticks: below the card's limit, where the step law is.
  CHECK(state_of(t.status_word) == State::kActive && u_move > 4.9 && u_move < 9.9);
  t = tick_frame(b, a, 6, kCode0275, kActive, true, 0.27f);
  CHECK(t.setpoint_m == 0.27f && t.valve_code == hal::kIdealDac.min_code);
  t = tick_frame(b, a, 7, kCode0275, kActive, true, 0.28f);  // the profile does not come back
  CHECK(t.valve_code == hal::kIdealDac.max_code);

  // While the valve is driven: no bench, no reconfiguration, no link-mode request.
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 100000}))).status ==
        Status::kBusy);
  CHECK(status_of(exchange(b, a, protocol::encode(cfg))).status == Status::kBusy);
  CHECK(status_of(exchange(b, a, empty(protocol::device::kLinkMode))).status == protocol::kBadState);
  protocol::MonitorWire m{supervisor::Monitor::kLinkTimeout, true, supervisor::Reaction::kDisable, 0.0f, 200};
  CHECK(status_of(exchange(b, a, protocol::encode(m))).status == protocol::kBadState);

  // The host goes silent: 50 ms (the link monitor's 50 ticks, 800000
  // counts of the 16 MHz timestamp) after the last tick frame, the main
  // loop runs one tick with the request lowered: valve off, centred,
  // without a host tick; the link is latched lost.
  const std::uint32_t last_heard = b.clock;
  b.clock = last_heard + 799999;
  a.poll();
  CHECK(b.valve_enabled && a.state() == State::kActive);
  b.clock = last_heard + 800000;
  a.poll();
  CHECK(!b.valve_enabled && b.valve_code == 0);
  CHECK(a.state() == State::kDisabled && (a.status_word() & protocol::kStatusLinkLost));
  // A master that comes back asking for ACTIVE stays off: reset first,
  // with the request lowered.
  for (std::uint32_t k = 5; k < 9; ++k) t = tick_frame(b, a, k, kCode0275, kActive);
  CHECK(state_of(t.status_word) == State::kDisabled && !b.valve_enabled);
  t = tick_frame(b, a, 9, kCode0275, kDisabled | kReset);
  CHECK(!(t.status_word & protocol::kStatusLinkLost));
  t = tick_frame(b, a, 10, kCode0275, kActive);
  CHECK(state_of(t.status_word) == State::kHold && b.valve_enabled);
  t = tick_frame(b, a, 11, kCode0275, kDisabled);
  CHECK(state_of(t.status_word) == State::kDisabled);

  // Fault history: a position code outside the converter range while
  // driving is recorded with its tick and code; clear empties it.
  tick_frame(b, a, 12, kCode0275, kActive);
  tick_frame(b, a, 13, kCode0275, kActive);
  t = tick_frame(b, a, 14, -5, kActive);
  CHECK(t.fault_taken == supervisor::FaultCode::kPositionRange && !b.valve_enabled);
  protocol::FaultReply fr{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::FaultRead{0})), fr));
  CHECK(fr.size == 1 && fr.total == 1 && fr.code == supervisor::FaultCode::kPositionRange);
  CHECK(fr.value == -5.0f);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::FaultRead{3})), fr));
  CHECK(fr.index == 3 && fr.code == supervisor::FaultCode::kNone);
  t = tick_frame(b, a, 15, kCode0275, kDisabled);
  t = tick_frame(b, a, 16, kCode0275, kDisabled | kReset);
  CHECK(state_of(t.status_word) == State::kDisabled);
  CHECK(status_of(exchange(b, a, empty(protocol::device::kFaultClear))).status == Status::kOk);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::FaultRead{0})), fr));
  CHECK(fr.size == 0 && fr.total == 0 && fr.code == supervisor::FaultCode::kNone);

  // Monitor configuration and read-back, validated by the supervisor's rules.
  CHECK(status_of(exchange(b, a, protocol::encode(m))).status == Status::kOk);
  protocol::MonitorWire back{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::MonitorGet{supervisor::Monitor::kLinkTimeout})), back, true));
  CHECK(back.debounce_ticks == 200 && back.reaction == supervisor::Reaction::kDisable && back.enabled);
  protocol::MonitorWire unsafe{supervisor::Monitor::kPositionInput, true, supervisor::Reaction::kHold, 0.0f, 1};
  s = status_of(exchange(b, a, protocol::encode(unsafe)));
  CHECK(s.status == Status::kBadValue &&
        s.detail == static_cast<std::uint8_t>(supervisor::SupervisorConfigError::kReaction));

  // Damaged, unknown and out-of-range requests each get a status.
  protocol::Wire w = protocol::encode(cfg);
  w.bytes[6] ^= 0x40;
  CHECK(status_of(exchange(b, a, w)).status == Status::kBadFrame);
  CHECK(status_of(exchange(b, a, protocol::encode_frame(0x7E, nullptr, 0))).status == Status::kUnknownType);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Setpoint{0.6f}))).status == Status::kBadValue);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 0}))).status ==
        Status::kBadValue);
  // In DISABLED the bench runs.
  protocol::BenchReply br{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kMeasured, 50})), br));
  CHECK(br.iterations == 50 && br.estimator == core::Estimator::kMeasured && !b.masked);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::BenchMotion{{core::Estimator::kObserver, 50}})), br));
  CHECK(br.iterations == 50 && !b.masked);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::BenchMotion{{core::Estimator::kObserver, 0}}))).status ==
        Status::kBadValue);
}

// The paper's unsupervised PIL ticks (kSample), link mode only.
void unsupervised_link() {
  FakeBoard b;
  App a(b);
  g_app = &a;
  a.start();
  CHECK(status_of(exchange(b, a, empty(protocol::device::kLinkMode))).status == Status::kOk);
  CHECK(status_of(exchange(b, a, protocol::encode(core::ControllerConfig{}))).status == Status::kOk);
  // Configured, no control word yet: the gate is shut.
  protocol::CommandReply c{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{1, {kCode0275, 0, 0, true}})), c));
  CHECK(c.fault == 0 && !b.valve_enabled && c.valve_code == 0);
  control(b, a, kActive);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{2, {kCode0275, 0, 0, true}})), c));
  CHECK(c.fault == 0 && b.valve_enabled && c.valve_code == hal::kIdealDac.max_code);
  CHECK(c.estimate[0] == hal::counts_to_metres(kCode0275, hal::kIdealAdc));
  // Supervised tick frames do not mix with unsupervised ticks.
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Tick{3, {kCode0275, 0, 0, true}, kActive, true, false, 0}))).status ==
        protocol::kBadState);
  // A silent host: the valve goes off after the link timeout.
  b.clock += 800000;
  a.poll();
  CHECK(!b.valve_enabled && b.valve_code == 0);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{3, {kCode0275, 0, 0, true}})), c));
  CHECK(!b.valve_enabled && c.valve_code == 0);  // until the master asks again
  control(b, a, kActive);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{4, {kCode0275, 0, 0, true}})), c));
  CHECK(b.valve_enabled);

  // Unsupervised move-to: validated on the target (stroke, limit ranges),
  // then the loop follows the profile. Reconfigured at rest at 0.275 m, the
  // first tick's command is the feedforward of the first reference state:
  // j = 1620 m/s^3 held 1 ms, tick-averaged 1620 (1/324 + 0.1e-3/1.8 +
  // 1e-6/0.06) = 5.09 V, far below the step's saturated 10 V.
  const motion::Limits lim = motion::default_limits();
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::MoveTo{0.6f, lim}))).status == Status::kBadValue);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::MoveTo{0.28f, {lim.velocity_mps, 0.0f, lim.jerk_mps3}})))
            .status == Status::kBadValue);
  control(b, a, kDisabled);
  core::ControllerConfig cfg{};
  cfg.setpoint_m = hal::counts_to_metres(kCode0275, hal::kIdealAdc);
  CHECK(status_of(exchange(b, a, protocol::encode(cfg))).status == Status::kOk);
  const protocol::StatusReply s = status_of(exchange(b, a, protocol::encode(protocol::MoveTo{0.28f, lim})));
  CHECK(s.status == Status::kOk && s.request == protocol::kMoveToType && !b.masked);
  control(b, a, kActive);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Sample{5, {kCode0275, 0, 0, true}})), c));
  const double u = hal::counts_to_volts(c.valve_code, hal::kIdealDac);
  std::printf("unsupervised move-to, first tick: fault %u, %.4f V\n", unsigned(c.fault), u);
  CHECK(c.fault == 0 && b.valve_enabled && u > 4.9 && u < 5.3);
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
  CHECK(!b.masked && !b.watchdog);
  // One sample or tick frame neither switches the running board to link
  // ticks nor lifts the busy guard.
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Sample{9, {kCode0275, 0, 0, false}}))).status ==
        protocol::kBadState);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Tick{9, {kCode0275, 0, 0, false}, kActive, true, false, 0}))).status ==
        protocol::kBadState);
  CHECK(b.hw_ticks && !b.link_mode);
  CHECK(status_of(exchange(b, a, protocol::encode(core::ControllerConfig{}))).status == Status::kBusy);
  // DISABLED ticks keep the valve off; no watchdog yet.
  b.sample = {kCode0275, 0, 0, false};
  app::aquaservo_on_tick();
  CHECK(!b.valve_enabled && !b.watchdog && a.state() == State::kDisabled);
  // A bench in DISABLED services the watchdog every 64 steps of each batch.
  const int services_before = b.services;
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 130})), br));
  CHECK(b.services - services_before == 3 + 3);  // steps 0, 64, 128 of each batch
  // A drive request starts the watchdog before the valve can first be
  // enabled; from then on no bench.
  protocol::DeviceStatus d = control(b, a, kActive);
  CHECK(b.watchdog && !b.masked && state_of(d.status_word) == State::kDisabled);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Bench{core::Estimator::kObserver, 100000}))).status ==
        Status::kBusy);
  app::aquaservo_on_tick();  // HOLD
  app::aquaservo_on_tick();  // ACTIVE
  CHECK(a.state() == State::kActive && b.valve_enabled);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::Setpoint{0.25f}))).status == Status::kOk);
  b.due_lag = 7;
  app::aquaservo_on_tick();
  CHECK(b.valve_enabled && b.valve_code == hal::kIdealDac.min_code);  // 0.25 m < 0.275 m: full reverse
  CHECK(a.timing().read().latency.max == 7);  // the hardware ticks are timed
  // Back to rest where it is, so no other monitor has a reason to trip.
  CHECK(status_of(exchange(b, a, protocol::encode(
            protocol::Setpoint{hal::counts_to_metres(kCode0275, hal::kIdealAdc)}))).status == Status::kOk);

  // The supervisor's link monitor on the board's own ticks: the tick that
  // takes the setpoint heard the master; the 50th silent one after it
  // trips, and the HOLD reaction follows.
  int ticks = 0;
  while (a.state() == State::kActive && ticks < 100) {
    app::aquaservo_on_tick();
    ++ticks;
  }
  CHECK(ticks == 1 + 50 && a.state() == State::kFaultReaction);
  app::aquaservo_on_tick();
  CHECK(a.state() == State::kFaultHold && b.valve_enabled);
  CHECK(state_of(control(b, a, kDisabled).status_word) == State::kFaultHold);  // taken at the next tick
  app::aquaservo_on_tick();
  CHECK(a.state() == State::kFaultDisabled && !b.valve_enabled && b.valve_code == 0);
  control(b, a, kDisabled | kReset);
  app::aquaservo_on_tick();
  CHECK(a.state() == State::kDisabled);

  // Link mode by request, from DISABLED: the board's ticks stop, and its
  // physical valve enable is never raised again, though the loop computes.
  CHECK(status_of(exchange(b, a, empty(protocol::device::kLinkMode))).status == Status::kOk);
  CHECK(!b.hw_ticks && b.link_mode);
  protocol::TickReply t{};
  for (std::uint32_t k = 0; k < 3; ++k) t = tick_frame(b, a, 20 + k, kCode0275, kActive);
  CHECK(state_of(t.status_word) == State::kActive && t.valve_code == b.valve_code);
  CHECK(t.valve_code != 0 && !b.valve_enabled && !t.valve_enabled);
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
  unsupervised_link();
  sensor_board();
  return aquaservo::test::finish("test_firmware_app");
}
