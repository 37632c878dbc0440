// The identification experiment on the target application (firmware/app's
// IdentService behind FirmwareApp), over the host board double: the start
// is refused outside DISABLED, with a drive request pending and with each
// kind of bad setting (reason in the detail byte); a run writes exactly the
// experiment's commands and ends in DISABLED with the valve at the closed
// centre; the monitors stop it (stroke limit, open wire, the link monitor
// on a board with its own ticks); abort, a lowered request and a silent
// host stop it; the two monitors it switches off come back.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "aquaservo/app/firmware_app.h"
#include "check.h"
#include "fake_board.h"

namespace {

using namespace aquaservo;
using protocol::IdentPhase;
using protocol::Status;
using test::FakeBoard;
using App = app::FirmwareApp<FakeBoard>;
using State = supervisor::DeviceState;
App* g_app = nullptr;

constexpr std::uint16_t kActive = supervisor::ControlWord::kRequestActive;
constexpr std::uint16_t kHold = supervisor::ControlWord::kRequestHold;
constexpr std::uint16_t kDisabled = supervisor::ControlWord::kRequestDisabled;
constexpr std::uint16_t kReset = supervisor::ControlWord::kFaultReset;

using test::exchange;
using test::status_of;

State state_of(std::uint16_t w) { return static_cast<State>(w & supervisor::StatusWord::kStateMask); }

// Ideal-ADC code of a position (the board double's converter).
std::int32_t code_of(double y_m) {
  return static_cast<std::int32_t>(std::llround(y_m / static_cast<double>(hal::kIdealAdc.metres_per_count)));
}
float metres(std::int32_t code) { return hal::counts_to_metres(code, hal::kIdealAdc); }

protocol::TickReply tick(FakeBoard& b, App& a, std::uint32_t seq, std::int32_t code, std::uint16_t word) {
  protocol::TickReply t{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Tick{seq, {code, 0, 0, true}, word, true, false, 0.0f})), t));
  return t;
}

Status start(FakeBoard& b, App& a, const ident::IdentConfig& c, std::uint8_t* detail = nullptr) {
  const protocol::StatusReply s = status_of(exchange(b, a, protocol::encode(protocol::IdentStart{c})));
  if (detail != nullptr) *detail = s.detail;
  return s.status;
}

protocol::IdentReply get(FakeBoard& b, App& a) {
  protocol::IdentReply r{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode_empty(protocol::ident_msg::kGet)), r));
  return r;
}

bool monitor_enabled(FakeBoard& b, App& a, supervisor::Monitor m) {
  protocol::MonitorWire w{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::MonitorGet{m})), w, true));
  return w.enabled;
}

ident::IdentConfig short_run() {
  ident::IdentConfig c{};
  c.duration_ticks = 120;
  c.bias_half_ticks = 40;
  return c;
}

constexpr double kHoldM = 0.25;

// A link-mode board, configured, DISABLED, at the hold position.
void to_disabled(FakeBoard& b, App& a) {
  a.start();
  CHECK(status_of(exchange(b, a, protocol::encode_empty(protocol::device::kLinkMode))).status == Status::kOk);
  // Before the configuration: INIT, no start.
  tick(b, a, 0, code_of(kHoldM), kDisabled);
  std::uint8_t d = 0;
  CHECK(start(b, a, short_run(), &d) == protocol::kBadState && d == static_cast<std::uint8_t>(State::kInit));
  CHECK(status_of(exchange(b, a, protocol::encode(core::ControllerConfig{}))).status == Status::kOk);
  const protocol::TickReply t = tick(b, a, 1, code_of(kHoldM), kDisabled);
  CHECK(state_of(t.status_word) == State::kDisabled);
}

// Refusals: each bad field with its reason; outside DISABLED; a drive
// request pending; a damaged frame. None of them changes anything.
void refusals() {
  FakeBoard b;
  App a(b);
  g_app = &a;
  to_disabled(b, a);
  using E = ident::IdentError;
  struct Bad { const char* what; ident::IdentConfig c; E e; };
  ident::IdentConfig c = short_run();
  Bad bad[] = {{"amplitude 0", c, E::kAmplitude}, {"bias 5.5", c, E::kBias}, {"NaN bias", c, E::kBias},
               {"bit 101", c, E::kBitTicks}, {"half 0", c, E::kBiasHalfTicks},
               {"duration 99", c, E::kDuration}, {"duration 60001", c, E::kDuration},
               {"limit 10.5", c, E::kLimit}, {"amp+bias > limit", c, E::kLimit},
               {"window below soft min", c, E::kWindow}, {"window reversed", c, E::kWindow},
               {"NaN hold", c, E::kHold}, {"hold on the window edge", c, E::kHold},
               {"position outside window", c, E::kPosition}, {"bias ratio 0.5", c, E::kBiasRatio},
               {"bias x ratio > limit", c, E::kLimit}};
  bad[0].c.amplitude_v = 0.0f;
  bad[1].c.bias_v = 5.5f;
  bad[2].c.bias_v = std::nanf("");
  bad[3].c.bit_ticks = 101;
  bad[4].c.bias_half_ticks = 0;
  bad[5].c.duration_ticks = 99;
  bad[6].c.duration_ticks = 60001;
  bad[7].c.limit_v = 10.5f;
  bad[8].c.amplitude_v = 4.0f, bad[8].c.bias_v = 2.0f, bad[8].c.limit_v = 5.0f;
  bad[9].c.soft_min_m = 0.001f;  // the stroke monitor's soft minimum is 2 mm
  bad[10].c.soft_min_m = 0.4f, bad[10].c.soft_max_m = 0.3f;
  bad[11].c.hold_m = std::nanf("");
  bad[12].c.hold_m = bad[12].c.soft_min_m;
  bad[13].c.soft_min_m = 0.3f, bad[13].c.hold_m = 0.35f;  // the axis is at 0.25 m
  bad[14].c.bias_level_ratio = 0.5f;
  bad[15].c.bias_v = 4.0f, bad[15].c.bias_level_ratio = 2.5f;  // 0.16 + 10 V
  for (const Bad& x : bad) {
    std::uint8_t d = 0;
    const Status s = start(b, a, x.c, &d);
    if (s != Status::kBadValue || d != static_cast<std::uint8_t>(x.e))
      std::fprintf(stderr, "%s: status %d detail %d\n", x.what, static_cast<int>(s), d);
    CHECK(s == Status::kBadValue && d == static_cast<std::uint8_t>(x.e));
  }
  CHECK(get(b, a).phase == IdentPhase::kIdle);
  CHECK(monitor_enabled(b, a, supervisor::Monitor::kFollowingError));
  // A damaged start (one byte short) and a get with a payload.
  protocol::Wire w = protocol::encode(protocol::IdentStart{c});
  CHECK(status_of(exchange(b, a, protocol::encode_frame(w.bytes[2], w.bytes + 4, w.bytes[3] - 1u))).status ==
        Status::kBadFrame);
  const std::uint8_t one = 1;
  CHECK(status_of(exchange(b, a, protocol::encode_frame(0x42, &one, 1))).status == Status::kBadFrame);
  // A drive request pending for the next tick, then HOLD: refused with the state.
  protocol::DeviceStatus ds{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Control{kActive})), ds));
  std::uint8_t d = 0;
  CHECK(start(b, a, c, &d) == protocol::kBadState && d == static_cast<std::uint8_t>(State::kDisabled));
  CHECK(state_of(tick(b, a, 2, code_of(kHoldM), kActive).status_word) == State::kHold);
  CHECK(start(b, a, c, &d) == protocol::kBadState && d == static_cast<std::uint8_t>(State::kHold));
  CHECK(get(b, a).phase == IdentPhase::kIdle && b.valve_enabled);
}

// One whole run: the board's valve codes are the experiment's, tick by
// tick, from the first tick the master requests ACTIVE; it ends in
// DISABLED at the closed centre and stays there until the master lowers
// its request; the monitors it switched off are back afterwards.
void run_to_end() {
  FakeBoard b;
  App a(b);
  g_app = &a;
  to_disabled(b, a);
  const ident::IdentConfig c = short_run();
  CHECK(start(b, a, c) == Status::kOk);
  CHECK(start(b, a, c) == Status::kBusy);  // one at a time
  protocol::IdentReply r = get(b, a);
  CHECK(r.phase == IdentPhase::kArmed && r.ticks == 0 && r.duration_ticks == 120);
  CHECK(!monitor_enabled(b, a, supervisor::Monitor::kFollowingError));
  CHECK(!monitor_enabled(b, a, supervisor::Monitor::kInnovation));
  CHECK(monitor_enabled(b, a, supervisor::Monitor::kStrokeLimit));
  // Armed, the master still asks for DISABLED: nothing moves.
  protocol::TickReply t = tick(b, a, 2, code_of(kHoldM), kDisabled);
  CHECK(state_of(t.status_word) == State::kDisabled && !b.valve_enabled && get(b, a).phase == IdentPhase::kArmed);

  ident::IdentExperiment ref(c);  // the same experiment, fed the same positions
  double y = kHoldM;
  std::uint32_t mismatches = 0;
  int max_code_seen = 0;
  for (std::uint32_t k = 0; k <= c.duration_ticks; ++k) {
    const std::int32_t code = code_of(y);
    t = tick(b, a, 10 + k, code, kActive);
    const std::int32_t want = hal::volts_to_counts(ref.step(metres(code)).valve_v, hal::kIdealDac);
    if (t.valve_code != want || !t.valve_enabled) ++mismatches;
    if (t.valve_code > max_code_seen) max_code_seen = t.valve_code;
    CHECK(state_of(t.status_word) == (k == 0 ? State::kHold : State::kActive));
    // The estimate is not run: the monitors see none, and the reply carries zeros.
    CHECK(t.estimate[0] == 0.0f && t.estimate[1] == 0.0f);
    y += 1e-5 * hal::counts_to_volts(t.valve_code, hal::kIdealDac);  // a crude integrator plant
  }
  std::printf("run to end: %u ticks, %u command mismatches, last code %d\n", c.duration_ticks + 1, mismatches,
              t.valve_code);
  CHECK(mismatches == 0);
  CHECK(max_code_seen > hal::volts_to_counts(1.5f, hal::kIdealDac));  // bias + PRBS reached the valve
  CHECK(t.valve_code == hal::kIdealDac.zero_code);  // the duration's last tick: 0 V
  CHECK(get(b, a).phase == IdentPhase::kDone && get(b, a).ticks == c.duration_ticks);
  // Next tick, the master still asking for ACTIVE: DISABLED, closed centre, enable off.
  for (std::uint32_t k = 0; k < 3; ++k) {
    t = tick(b, a, 200 + k, code_of(y), kActive);
    CHECK(state_of(t.status_word) == State::kDisabled && !t.valve_enabled && !b.valve_enabled);
    CHECK(t.valve_code == hal::kIdealDac.zero_code && b.valve_code == hal::kIdealDac.zero_code);
  }
  CHECK(monitor_enabled(b, a, supervisor::Monitor::kFollowingError));
  CHECK(monitor_enabled(b, a, supervisor::Monitor::kInnovation));
  // The master lowers its request, then asks again: the controller drives (HOLD).
  tick(b, a, 210, code_of(y), kDisabled);
  t = tick(b, a, 211, code_of(y), kActive);
  CHECK(state_of(t.status_word) == State::kHold && t.valve_enabled && get(b, a).phase == IdentPhase::kDone);
  CHECK(t.estimate[0] != 0.0f);  // the controller's observer, re-primed at the position
  // The experiment's own stop window: the position leaves it (0.46 m,
  // still inside the stroke monitor's 0.498 m): 0 V, then DISABLED.
  tick(b, a, 212, code_of(y), kDisabled);
  CHECK(start(b, a, c) == Status::kOk);
  t = tick(b, a, 213, code_of(y), kActive);
  CHECK(t.valve_enabled && t.valve_code != hal::kIdealDac.zero_code);
  t = tick(b, a, 214, code_of(0.46), kActive);
  CHECK(t.valve_code == hal::kIdealDac.zero_code && get(b, a).phase == IdentPhase::kStopped);
  t = tick(b, a, 215, code_of(0.46), kActive);
  CHECK(state_of(t.status_word) == State::kDisabled && !b.valve_enabled && t.fault_taken == supervisor::FaultCode::kNone);
}

// A monitor stops it with its configured reaction: the position beyond
// the soft limit (stroke monitor, DISABLE), an open wire (position input).
void monitors_stop_it() {
  FakeBoard b;
  App a(b);
  g_app = &a;
  to_disabled(b, a);
  ident::IdentConfig c = short_run();
  c.soft_max_m = 0.498f;  // the stop window reaches the stroke monitor's limit
  CHECK(start(b, a, c) == Status::kOk);
  for (std::uint32_t k = 0; k < 5; ++k) tick(b, a, 10 + k, code_of(kHoldM), kActive);
  CHECK(get(b, a).phase == IdentPhase::kRunning && get(b, a).ticks == 5);
  protocol::TickReply t = tick(b, a, 15, code_of(0.4985), kActive);
  CHECK(t.fault_taken == supervisor::FaultCode::kStrokeLimit);
  CHECK(state_of(t.status_word) == State::kFaultReaction && !b.valve_enabled && b.valve_code == 0);
  protocol::IdentReply r = get(b, a);
  CHECK(r.phase == IdentPhase::kFault && r.fault == static_cast<std::uint8_t>(supervisor::FaultCode::kStrokeLimit));
  CHECK(r.ticks == 5);
  t = tick(b, a, 16, code_of(kHoldM), kActive);
  CHECK(state_of(t.status_word) == State::kFaultDisabled && !b.valve_enabled);
  CHECK(monitor_enabled(b, a, supervisor::Monitor::kFollowingError));
  // Reset with the request lowered, then an open wire mid-run.
  tick(b, a, 17, code_of(kHoldM), kDisabled);
  t = tick(b, a, 18, code_of(kHoldM), kDisabled | kReset);
  CHECK(state_of(t.status_word) == State::kDisabled);
  CHECK(start(b, a, short_run()) == Status::kOk);
  for (std::uint32_t k = 0; k < 3; ++k) tick(b, a, 20 + k, code_of(kHoldM), kActive);
  t = tick(b, a, 23, -1, kActive);  // below the converter's codes
  CHECK(t.fault_taken == supervisor::FaultCode::kPositionRange && !b.valve_enabled && b.valve_code == 0);
  r = get(b, a);
  CHECK(r.phase == IdentPhase::kFault && r.fault == static_cast<std::uint8_t>(supervisor::FaultCode::kPositionRange));
}

// Abort request, a request lowered to HOLD, a silent host: each ends the
// run, DISABLED from the next tick, never the controller's HOLD.
void stops() {
  FakeBoard b;
  App a(b);
  g_app = &a;
  to_disabled(b, a);
  const ident::IdentConfig c = short_run();
  // Abort while armed: disarmed, nothing driven.
  CHECK(start(b, a, c) == Status::kOk);
  CHECK(status_of(exchange(b, a, protocol::encode_empty(protocol::ident_msg::kAbort))).status == Status::kOk);
  CHECK(get(b, a).phase == IdentPhase::kAborted);
  CHECK(state_of(tick(b, a, 2, code_of(kHoldM), kDisabled).status_word) == State::kDisabled);
  CHECK(monitor_enabled(b, a, supervisor::Monitor::kFollowingError));
  // Abort while running.
  CHECK(start(b, a, c) == Status::kOk);
  for (std::uint32_t k = 0; k < 4; ++k) tick(b, a, 10 + k, code_of(kHoldM), kActive);
  CHECK(b.valve_enabled);
  CHECK(status_of(exchange(b, a, protocol::encode_empty(protocol::ident_msg::kAbort))).status == Status::kOk);
  protocol::TickReply t = tick(b, a, 14, code_of(kHoldM), kActive);
  CHECK(state_of(t.status_word) == State::kDisabled && !b.valve_enabled && t.valve_code == 0);
  CHECK(get(b, a).phase == IdentPhase::kAborted && get(b, a).ticks == 4);
  // The master lowers its request to HOLD mid-run: DISABLED, not the
  // controller's hold.
  tick(b, a, 15, code_of(kHoldM), kDisabled);
  CHECK(start(b, a, c) == Status::kOk);
  for (std::uint32_t k = 0; k < 4; ++k) tick(b, a, 20 + k, code_of(kHoldM), kActive);
  t = tick(b, a, 24, code_of(kHoldM), kHold);
  CHECK(state_of(t.status_word) == State::kDisabled && !b.valve_enabled && get(b, a).phase == IdentPhase::kAborted);
  // The host falls silent mid-run: the link watch lowers the request.
  tick(b, a, 25, code_of(kHoldM), kDisabled);
  CHECK(start(b, a, c) == Status::kOk);
  for (std::uint32_t k = 0; k < 4; ++k) tick(b, a, 30 + k, code_of(kHoldM), kActive);
  CHECK(b.valve_enabled);
  b.clock += 800000;  // 50 ms of the 16 MHz timestamp
  a.poll();
  CHECK(!b.valve_enabled && b.valve_code == 0 && a.state() == State::kDisabled);
  CHECK(get(b, a).phase == IdentPhase::kAborted && (a.status_word() & protocol::kStatusLinkLost));
}

// A board on its own ticks (the STM32's way, not link mode): the
// experiment drives the physical valve after the watchdog started, and
// the link monitor (ACTIVE, 50 ticks without a heartbeat) stops it with
// its HOLD reaction: FAULT_HOLD, the controller re-primed holds.
void own_ticks() {
  FakeBoard b;
  b.has_sensors = true;
  b.sample = {code_of(kHoldM), 0, 0, false};
  App a(b);
  g_app = &a;
  a.start();
  CHECK(status_of(exchange(b, a, protocol::encode(core::ControllerConfig{}))).status == Status::kOk);
  app::aquaservo_on_tick();
  CHECK(a.state() == State::kDisabled);
  // The controller runs first, elsewhere (0.30 m), so that its observer
  // holds a state the experiment makes stale.
  b.sample = {code_of(0.30), 0, 0, false};
  protocol::DeviceStatus ds{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Control{kActive})), ds));
  for (int k = 0; k < 5; ++k) app::aquaservo_on_tick();
  CHECK(a.state() == State::kActive && std::fabs(a.loop().last_command().estimate(0, 0) - 0.30f) < 1e-4f);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Control{kDisabled})), ds));
  app::aquaservo_on_tick();
  CHECK(a.state() == State::kDisabled);
  // The fake axis moves to the hold position only with the valve off: a
  // driven jump of 20 mm in one tick is a fault for the supervision
  // observer (issue 16).
  b.sample = {code_of(kHoldM), 0, 0, false};
  app::aquaservo_on_tick();
  CHECK(start(b, a, short_run()) == Status::kOk);
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Control{kActive})), ds));
  CHECK(b.watchdog);
  int ticks = 0;
  while (a.ident().phase() != IdentPhase::kFault && ticks < 100) {
    app::aquaservo_on_tick();
    ++ticks;
    if (ticks < 40) CHECK(b.valve_enabled && a.ident().phase() == IdentPhase::kRunning);
  }
  std::printf("own ticks: link monitor stopped the experiment after %d ticks\n", ticks);
  CHECK(a.ident().phase() == IdentPhase::kFault && ticks == 52);  // HOLD, entering ACTIVE, then the 50th silent tick in ACTIVE
  protocol::IdentReply r = get(b, a);
  CHECK(r.fault == static_cast<std::uint8_t>(supervisor::FaultCode::kLinkTimeout));
  CHECK(b.enabled_without_watchdog == 0);
  app::aquaservo_on_tick();
  CHECK(a.state() == State::kFaultHold && b.valve_enabled);
  // The controller holds, its observer re-primed at the position: at rest
  // on the hold setpoint its command is ~0 V (the experiment's would be
  // the 0.8 V bias plus the PRBS).
  const double u = hal::counts_to_volts(b.valve_code, hal::kIdealDac);
  std::printf("own ticks: FAULT_HOLD command %.3g V, estimate %.6f m\n", u,
              static_cast<double>(a.loop().last_command().estimate(0, 0)));
  CHECK(std::fabs(u) < 0.05);
  CHECK(std::fabs(a.loop().last_command().estimate(0, 0) - kHoldM) < 1e-6);
}

}  // namespace

extern "C" void aquaservo_on_tick() {
  if (g_app != nullptr) g_app->tick();
}

int main() {
  refusals();
  run_to_end();
  monitors_stop_it();
  stops();
  own_ticks();
  return test::finish("test_ident_service");
}
