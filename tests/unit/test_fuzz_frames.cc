// Fuzz test of the target application's link (firmware/app) over the host
// board double: a seeded generator of random and mutated frames (no
// external package) sends >= 1.4e6 frames through FirmwareApp::poll() in
// four device situations, and after every frame that the application
// refused, or that only reads, checks that the device state, the status
// word, the setpoint, the supervisor configuration, the master inputs
// pending for the next tick and the valve outputs are exactly as before.
// Frames the application accepted (a valid control word, setpoint, tick,
// configuration, trace arm or trigger ...) may change them; the snapshot
// is then retaken. The telemetry group (trace capture, timing download)
// is in the generator too: its refused frames must not arm, trigger or
// change the capture either.
//
// usage: test_fuzz_frames [FRAMES_PER_SITUATION [SEED]]   (default 350000, seed 1)
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>

#include "aquaservo/app/firmware_app.h"
#include "check.h"
#include "fake_board.h"

namespace {

using namespace aquaservo;
using test::FakeBoard;
using App = app::FirmwareApp<FakeBoard>;
App* g_app = nullptr;
using State = supervisor::DeviceState;

// xorshift64*: small, seeded, the same sequence on every platform.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 0x2545F4914F6CDD1Dull;
  }
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(next() % n); }
};

struct Snapshot {
  State state;
  std::uint16_t status_word;
  float setpoint_m;
  supervisor::SupervisorConfig config;
  loop::MasterInputs master;
  std::int32_t valve_code;
  bool valve_enabled;
  bool hw_ticks, link_mode, watchdog;
  // Telemetry: the capture's number, phase, records held, trigger source.
  std::uint16_t capture;
  trace::Phase phase;
  std::size_t trace_size;
  std::size_t post_ticks;
  bool on_fault;
  protocol::IdentPhase ident;  // the identification experiment's phase
};

Snapshot take(const App& a, const FakeBoard& b) {
  const app::TelemetryService& t = a.telemetry();
  return {a.state(), a.status_word(), a.loop().setpoint(), a.loop().supervisor().config(),
          a.master(), b.valve_code, b.valve_enabled, b.hw_ticks, b.link_mode, b.watchdog,
          t.capture(), t.ring().phase(), t.ring().size(), t.ring().post_ticks(), t.ring().on_fault(),
          a.ident().phase()};
}

bool same(const supervisor::SupervisorConfig& x, const supervisor::SupervisorConfig& y) {
  for (std::size_t i = 0; i < supervisor::kMonitorCount; ++i) {
    const auto &m = x.monitors[i], &n = y.monitors[i];
    if (m.enabled != n.enabled || std::memcmp(&m.threshold, &n.threshold, 4) != 0 ||
        m.debounce_ticks != n.debounce_ticks || m.reaction != n.reaction)
      return false;
  }
  return x.soft_min_m == y.soft_min_m && x.soft_max_m == y.soft_max_m &&
         x.following_speed_mps == y.following_speed_mps &&
         x.innovation_sigma_m == y.innovation_sigma_m &&
         x.innovation_drift == y.innovation_drift && x.sensor_noise_m == y.sensor_noise_m;
}

bool same(const Snapshot& x, const Snapshot& y) {
  return x.state == y.state && x.status_word == y.status_word &&
         std::memcmp(&x.setpoint_m, &y.setpoint_m, 4) == 0 && same(x.config, y.config) &&
         x.master.control_word == y.master.control_word &&
         x.master.command_received == y.master.command_received &&
         x.master.setpoint_received == y.master.setpoint_received &&
         std::memcmp(&x.master.setpoint_m, &y.master.setpoint_m, 4) == 0 &&
         x.valve_code == y.valve_code && x.valve_enabled == y.valve_enabled &&
         x.hw_ticks == y.hw_ticks && x.link_mode == y.link_mode && x.watchdog == y.watchdog &&
         x.capture == y.capture && x.phase == y.phase && x.trace_size == y.trace_size &&
         x.post_ticks == y.post_ticks && x.on_fault == y.on_fault && x.ident == y.ident;
}

const std::int32_t kCode0275 = 590558003;  // 0.275 m on the ideal ADC

// Valid frames of every request type: the seeds mutations start from.
protocol::Wire seed_frame(Rng& r) {
  namespace tl = protocol::telemetry;
  switch (r.below(23)) {
    case 0: return protocol::encode(protocol::Hello{});
    case 1: return protocol::encode(core::ControllerConfig{});
    case 2: return protocol::encode(protocol::Sample{r.below(1000), {kCode0275, 0.0f, 0.0f, true}});
    case 3: return protocol::encode(protocol::Setpoint{0.27f});
    case 4: return protocol::encode(protocol::Bench{core::Estimator::kObserver, 1});
    case 5: return protocol::encode(protocol::Observe{});
    case 6: return protocol::encode_empty(protocol::device::kLinkMode);
    case 7: return protocol::encode(protocol::Control{supervisor::ControlWord::kRequestActive});
    case 8: return protocol::encode_empty(protocol::device::kHeartbeat);
    case 9:
      return protocol::encode(protocol::MonitorWire{supervisor::Monitor::kLinkTimeout, true,
                                                    supervisor::Reaction::kDisable, 0.0f, 80});
    case 10: return protocol::encode(protocol::MonitorGet{supervisor::Monitor::kOverrun});
    case 11: return protocol::encode(protocol::FaultRead{0});
    case 12: return protocol::encode_empty(protocol::device::kFaultClear);
    case 13: return protocol::encode(protocol::TraceArm{static_cast<std::uint16_t>(r.below(600)), r.below(2) != 0});
    case 14: return protocol::encode_empty(tl::kTraceTrigger);
    case 15: return protocol::encode_empty(tl::kTraceInfo);
    case 16:
      return protocol::encode(protocol::TraceRead{static_cast<std::uint16_t>(r.below(3)),
                                                  static_cast<std::uint16_t>(r.below(520)),
                                                  static_cast<std::uint8_t>(r.below(18))});
    case 17: return protocol::encode_empty(tl::kTimingSnapshot);
    case 18:
      return protocol::encode(protocol::TimingRead{static_cast<std::uint16_t>(r.below(3)),
                                                   static_cast<protocol::TimingHistogram>(r.below(4)),
                                                   static_cast<std::uint16_t>(r.below(900))});
    case 19: return protocol::encode(protocol::IdentStart{ident::IdentConfig{}});
    case 20: return protocol::encode_empty(protocol::ident_msg::kAbort);
    case 21: return protocol::encode_empty(protocol::ident_msg::kGet);
    default:
      return protocol::encode(protocol::Tick{r.below(1000), {kCode0275, 0.0f, 0.0f, true},
                                             supervisor::ControlWord::kRequestActive, true, true,
                                             0.28f});
  }
}

// One fuzz frame: raw noise, a random frame with a good CRC, a mutated
// valid frame (re-CRCed so it reaches the decoders, or not), or a valid
// frame of the legacy version.
protocol::Wire fuzz_frame(Rng& r) {
  protocol::Wire w{};
  const std::uint32_t kind = r.below(8);
  if (kind == 0) {  // noise, may contain a sync byte
    w.size = 1 + r.below(protocol::kMaxFrameBytes);
    for (std::size_t i = 0; i < w.size; ++i) w.bytes[i] = static_cast<std::uint8_t>(r.next());
    return w;
  }
  if (kind <= 2) {  // random type and payload, good CRC
    std::uint8_t p[protocol::kMaxPayload];
    const std::size_t n = r.below(protocol::kMaxPayload + 1);
    for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(r.next());
    // A random byte, a device-group type, a telemetry type or an identification type.
    const std::uint32_t pick = r.below(5);
    const std::uint8_t type = pick < 2    ? static_cast<std::uint8_t>(r.next())
                              : pick == 2 ? static_cast<std::uint8_t>(0x01 + r.below(0x17))
                              : pick == 3 ? static_cast<std::uint8_t>(0x50 + r.below(0x10))
                                          : static_cast<std::uint8_t>(0x40 + r.below(3));
    return protocol::encode_frame(type, p, n);
  }
  w = seed_frame(r);
  if (kind == 7) return protocol::reframed(w, protocol::kLegacyVersion);
  // Mutate the payload: flip bits, overwrite bytes, change the length.
  std::uint8_t p[protocol::kMaxPayload];
  std::size_t n = w.bytes[3];
  std::memcpy(p, w.bytes + protocol::kHeaderBytes, n);
  const int edits = 1 + static_cast<int>(r.below(4));
  for (int e = 0; e < edits; ++e) {
    switch (r.below(4)) {
      case 0: if (n) p[r.below(static_cast<std::uint32_t>(n))] ^= static_cast<std::uint8_t>(1u << r.below(8)); break;
      case 1: if (n) p[r.below(static_cast<std::uint32_t>(n))] = static_cast<std::uint8_t>(r.next()); break;
      case 2: if (n) --n; break;
      default: if (n < protocol::kMaxPayload) p[n++] = static_cast<std::uint8_t>(r.next()); break;
    }
  }
  w = protocol::encode_frame(w.bytes[2], p, n);
  if (kind == 6) w.bytes[r.below(static_cast<std::uint32_t>(w.size))] ^= 0x10;  // CRC breaks (mostly)
  return w;
}

// The reply frames of one poll.
struct Replies {
  int frames = 0;
  bool accepted = false;  // a reply that says the request took effect
};

Replies classify(const FakeBoard& b) {
  Replies out;
  protocol::FrameParser p;
  for (std::uint8_t byte : b.tx) {
    if (p.push(byte) != protocol::ParseResult::kFrame) continue;
    ++out.frames;
    const protocol::Frame& f = p.frame();
    const auto t = static_cast<protocol::Type>(f.type);
    protocol::StatusReply st{};
    if (protocol::decode(f, st)) {
      if (st.status == protocol::Status::kOk) out.accepted = true;
    } else if (t == protocol::device::kStatusReply || t == protocol::device::kTickReply ||
               t == protocol::Type::kCommand) {
      out.accepted = true;  // control word, heartbeat, a tick
    }
    // hello, observe, bench, monitor and fault read-backs, trace info and
    // records, timing snapshots and bins only read.
  }
  return out;
}

struct Counts {
  long frames = 0, refused = 0, accepted = 0, changed_after_refusal = 0;
  long telemetry = 0, telemetry_accepted = 0;  // frames of the telemetry group (0x50..0x5F)
  long ident_armed = 0, ident_ran = 0;  // fuzz frames that armed / ran an identification
  long replayed = 0, replay_accepted = 0;  // commanding fuzz frames with a used sequence number
};

// Runs n fuzz frames against app a on board b; situation is re-entered
// by restore() whenever an accepted frame moved the device elsewhere, so
// the fuzzing stays in the situation under test most of the time.
template <class Restore>
void fuzz(const char* name, FakeBoard& b, App& a, Rng& r, long n, Restore restore, Counts& c) {
  Snapshot before = take(a, b);
  for (long i = 0; i < n; ++i) {
    // Most frames carry the next sequence number, so that the mutated
    // payloads reach the decoders; one in eight repeats a number already
    // used (a duplicate or an older frame), which must always be refused.
    const std::uint32_t last = a.sequence().last();  // the last number the target executed
    const bool replayed = r.below(8) == 0 && last > 4;
    const std::uint32_t seq = replayed ? last - r.below(4) : ++b.host_sequence;
    const protocol::Wire w = protocol::with_sequence(fuzz_frame(r), seq);
    b.rx.assign(w.bytes, w.bytes + w.size);
    b.rx_pos = 0;
    b.tx.clear();
    a.poll();
    // Noise may leave a frame half-parsed for the next one to complete: the
    // pair is then judged by its reply like any other frame.
    const Replies rep = classify(b);
    ++c.frames;
    const bool tele = w.size > 3 && w.bytes[0] == protocol::kSync && protocol::telemetry::is_request(w.bytes[2]);
    c.telemetry += tele ? 1 : 0;
    c.telemetry_accepted += tele && rep.accepted ? 1 : 0;
    const bool numbered = w.size > 3 && w.bytes[0] == protocol::kSync && protocol::sequenced(w.bytes[2]);
    if (replayed && numbered) {
      ++c.replayed;
      if (rep.accepted) ++c.replay_accepted;
    }
    if (rep.accepted) {
      ++c.accepted;
      const protocol::IdentPhase p = a.ident().phase();
      if (p != before.ident && p == protocol::IdentPhase::kArmed) ++c.ident_armed;
      if (p != before.ident && p == protocol::IdentPhase::kRunning) ++c.ident_ran;
      restore();
      before = take(a, b);
      continue;
    }
    ++c.refused;
    const Snapshot after = take(a, b);
    if (!same(before, after)) {
      ++c.changed_after_refusal;
      if (c.changed_after_refusal <= 5)
        std::fprintf(stderr, "%s: frame %ld (type 0x%02x, %zu bytes) changed the device\n", name, i,
                     w.size > 2 ? w.bytes[2] : 0, w.size);
      before = after;
    }
  }
}

// Ends a half-parsed frame: the parser hunts again after a bad CRC/length.
void resync(FakeBoard& b, App& a) {
  b.rx.assign(protocol::kMaxFrameBytes + 2, 0);
  b.rx_pos = 0;
  a.poll();
  b.tx.clear();
}

// Sends w exactly as given (a sequence number already in it, or none) after
// a resync; every reply frame, in order.
std::vector<protocol::Frame> send_as_is(FakeBoard& b, App& a, const protocol::Wire& w) {
  resync(b, a);
  b.rx.assign(w.bytes, w.bytes + w.size);
  b.rx_pos = 0;
  b.tx.clear();
  a.poll();
  protocol::FrameParser p;
  std::vector<protocol::Frame> out;
  for (std::uint8_t byte : b.tx)
    if (p.push(byte) == protocol::ParseResult::kFrame) out.push_back(p.frame());
  return out;
}

protocol::Frame exchange(FakeBoard& b, App& a, const protocol::Wire& raw) {
  const std::vector<protocol::Frame> f = send_as_is(b, a, protocol::with_sequence(raw, ++b.host_sequence));
  return f.empty() ? protocol::Frame{} : f.back();
}

// Commanding frames of every kind, with the setpoint moved to 0.45 m where
// the message has one (the replayed 0.45 m frame after 0.28).
protocol::Wire command_frame(std::uint32_t i, std::uint32_t tick) {
  switch (i % 12) {
    case 0: return protocol::encode(protocol::Setpoint{0.45f});
    case 1:
      return protocol::encode(protocol::Tick{tick, {kCode0275, 0.0f, 0.0f, true},
                                             supervisor::ControlWord::kRequestActive, true, true, 0.45f});
    case 2: return protocol::encode(protocol::Control{supervisor::ControlWord::kRequestActive});
    case 3: return protocol::encode(protocol::MoveTo{0.45f, motion::default_limits()});
    case 4: return protocol::encode(core::ControllerConfig{});
    case 5:
      return protocol::encode(protocol::MonitorWire{supervisor::Monitor::kLinkTimeout, true,
                                                    supervisor::Reaction::kDisable, 0.0f, 80});
    case 6: return protocol::encode_empty(protocol::device::kHeartbeat);
    case 7: return protocol::encode_empty(protocol::device::kFaultClear);
    case 8: return protocol::encode_empty(protocol::device::kLinkMode);
    case 9: return protocol::encode(protocol::Sample{tick, {kCode0275, 0.0f, 0.0f, true}});
    case 10: return protocol::encode(protocol::Control{supervisor::ControlWord::kRequestDisabled});
    default: return protocol::encode(protocol::IdentStart{ident::IdentConfig{}});
  }
}

// Whether the one reply to w (sent as it is) was the stale-frame refusal.
bool refused_stale(FakeBoard& b, App& a, const protocol::Wire& w) {
  const std::vector<protocol::Frame> f = send_as_is(b, a, w);
  protocol::StatusReply st{};
  return f.size() == 1 && protocol::decode(f[0], st) && st.status == protocol::kStaleFrame &&
         st.request == static_cast<protocol::Type>(w.bytes[2]);
}

// Replayed, duplicated and reordered commanding frames in the present
// state: for each kind, a fresh frame A then B (both handled as the state
// allows), then B again (duplicate), A again (replay), and C (number + 2)
// before D (number + 1, out of order): B, A and D must each be refused as
// stale with nothing of the device changed (state, setpoint, master's
// side, configuration, valve). restore() brings the state back after a
// fresh frame moved it.
template <class Restore>
void replay_cases(const char* name, FakeBoard& b, App& a, Restore restore, Counts& c) {
  for (std::uint32_t i = 0; i < 24; ++i) {
    restore();
    const std::uint32_t n = b.host_sequence;
    const protocol::Wire wa = protocol::with_sequence(command_frame(i, 100 + i), n + 1);
    const protocol::Wire wb = protocol::with_sequence(command_frame(i + 1, 200 + i), n + 2);
    const protocol::Wire wd = protocol::with_sequence(command_frame(i + 2, 300 + i), n + 3);
    const protocol::Wire wc = protocol::with_sequence(command_frame(i + 3, 400 + i), n + 4);
    b.host_sequence = n + 4;
    for (const protocol::Wire* fresh : {&wa, &wb}) send_as_is(b, a, *fresh);
    const protocol::Wire* stale[] = {&wb, &wa};
    for (const protocol::Wire* w : stale) {
      const Snapshot before = take(a, b);
      ++c.replayed;
      if (!refused_stale(b, a, *w) || !same(before, take(a, b))) {
        ++c.replay_accepted;
        std::fprintf(stderr, "%s: replay of type 0x%02x not refused as stale\n", name, w->bytes[2]);
      }
    }
    send_as_is(b, a, wc);  // the later frame first
    const Snapshot before = take(a, b);
    ++c.replayed;
    if (!refused_stale(b, a, wd) || !same(before, take(a, b))) {
      ++c.replay_accepted;
      std::fprintf(stderr, "%s: reordered type 0x%02x not refused as stale\n", name, wd.bytes[2]);
    }
  }
}

}  // namespace

extern "C" void aquaservo_on_tick() {
  if (g_app != nullptr) g_app->tick();
}

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 350000;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  std::printf("test_fuzz_frames: seed %llu, %ld frames per situation\n",
              static_cast<unsigned long long>(seed), n);
  Rng r{seed * 0x9E3779B97F4A7C15ull + 1};
  Counts c;

  // 1. A link-mode board in ACTIVE (supervised ticks from the host).
  {
    FakeBoard b;
    App a(b);
    g_app = &a;
    a.start();
    auto to_active = [&] {
      exchange(b, a, protocol::encode_empty(protocol::device::kLinkMode));
      exchange(b, a, protocol::encode(core::ControllerConfig{}));
      for (std::uint32_t k = 0; k < 6 && a.state() != State::kActive; ++k)
        exchange(b, a, protocol::encode(protocol::Tick{k, {kCode0275, 0, 0, true},
                                                       static_cast<std::uint16_t>(
                                                           supervisor::ControlWord::kRequestActive |
                                                           (k == 0 ? supervisor::ControlWord::kFaultReset : 0)),
                                                       true, true, 0.28f}));
      resync(b, a);
    };
    to_active();
    CHECK(a.state() == State::kActive && b.valve_enabled);
    fuzz("link ACTIVE", b, a, r, n, [&] { resync(b, a); }, c);
    replay_cases("link ACTIVE", b, a, [&] { if (a.state() != State::kActive) to_active(); }, c);
  }
  // 2. A board on its own ticks in ACTIVE, watchdog running.
  {
    FakeBoard b;
    b.has_sensors = true;
    b.sample = {kCode0275, 0, 0, false};
    App a(b);
    g_app = &a;
    a.start();
    exchange(b, a, protocol::encode(core::ControllerConfig{}));
    exchange(b, a, protocol::encode(protocol::Control{supervisor::ControlWord::kRequestActive}));
    for (int k = 0; k < 3; ++k) aquaservo_on_tick();
    CHECK(a.state() == State::kActive && b.valve_enabled && b.watchdog);
    fuzz("board ACTIVE", b, a, r, n, [&] { resync(b, a); }, c);
    CHECK(b.hw_ticks);  // no frame ever switched it to link ticks
    replay_cases("board ACTIVE", b, a, [&] { resync(b, a); }, c);
  }
  // 3. A link-mode board in DISABLED at 0.275 m, configured: where an
  // identification start is accepted (and a valid one is, then aborted).
  // Supervised tick frames have run, so no sample frame switches the
  // board to unsupervised ticks (a board that got there anyway is made anew).
  {
    FakeBoard b;
    std::optional<App> a;
    auto to_disabled = [&] {
      const auto tick = [&](std::uint32_t k, std::uint16_t word) {
        return exchange(b, *a, protocol::encode(protocol::Tick{k, {kCode0275, 0, 0, true}, word, true, false, 0.28f}));
      };
      if (!a || tick(0, supervisor::ControlWord::kRequestDisabled).type != std::uint8_t(protocol::device::kTickReply)) {
        b = FakeBoard{};
        a.emplace(b);
        g_app = &*a;
        a->start();
      }
      // An armed experiment stays armed for the fuzz frames to run it.
      if (a->state() != State::kDisabled || a->ident().phase() != protocol::IdentPhase::kArmed)
        exchange(b, *a, protocol::encode_empty(protocol::ident_msg::kAbort));
      exchange(b, *a, protocol::encode_empty(protocol::device::kLinkMode));
      exchange(b, *a, protocol::encode(core::ControllerConfig{}));
      for (std::uint32_t k = 0; k < 8 && (a->state() != State::kDisabled || a->ident().lowering()); ++k)
        tick(k, supervisor::ControlWord::kRequestDisabled | (k % 2 == 0 ? supervisor::ControlWord::kFaultReset : 0));
      resync(b, *a);
    };
    to_disabled();
    CHECK(a->state() == State::kDisabled && !b.valve_enabled);
    CHECK(exchange(b, *a, protocol::encode(protocol::IdentStart{ident::IdentConfig{}})).type == 0x80);
    CHECK(a->ident().phase() == protocol::IdentPhase::kArmed);
    CHECK(exchange(b, *a, protocol::encode_empty(protocol::ident_msg::kAbort)).type == 0x80);
    to_disabled();
    CHECK(a->ident().phase() == protocol::IdentPhase::kAborted);
    fuzz("link DISABLED", b, *a, r, n, to_disabled, c);
    replay_cases("link DISABLED", b, *a, to_disabled, c);
  }
  // 4. A fresh board (INIT): nothing configured, nothing driven.
  {
    FakeBoard b;
    b.has_sensors = true;
    App a(b);
    g_app = &a;
    a.start();
    fuzz("board INIT", b, a, r, n, [&] { resync(b, a); }, c);
    replay_cases("board INIT", b, a, [&] { resync(b, a); }, c);
  }
  std::printf("%ld frames: %ld refused or read-only, %ld accepted; %ld refusals changed the device\n",
              c.frames, c.refused, c.accepted, c.changed_after_refusal);
  std::printf("telemetry group: %ld frames, %ld accepted (arm, trigger)\n", c.telemetry, c.telemetry_accepted);
  CHECK(c.frames >= 4 * n);
  CHECK(c.changed_after_refusal == 0);
  std::printf("replayed, duplicated or reordered commanding frames: %ld, %ld not refused as stale\n",
              c.replayed, c.replay_accepted);
  CHECK(c.replayed > 10000 && c.replay_accepted == 0);
  std::printf("identification: %ld starts accepted, %ld runs driven by fuzz frames\n", c.ident_armed, c.ident_ran);
  CHECK(c.ident_armed > 0 && c.ident_ran > 0);
  CHECK(c.accepted > 0 && c.refused > c.accepted);  // the generator reaches both sides
  CHECK(c.telemetry_accepted > 0 && c.telemetry > 10 * c.telemetry_accepted);
  return test::finish("test_fuzz_frames");
}
