// Trace capture and timing download (firmware/trace, firmware/app
// telemetry_service.h, protocol telemetry group 0x50..0x5F):
// - the ring alone: wrap-around keeps exactly the last N ticks, oldest
//   first; the pre/post-trigger split for every post count of a small
//   ring; freeze on a fault only when armed for it; a frozen ring ignores
//   further ticks; arm refuses a post count >= N;
// - the application over the host board double: arm, supervised tick
//   frames, trigger by command and by a position fault, download in
//   chunks that reassemble exactly the tick replies of the same session,
//   the refusals (not frozen, stale capture, out of range), and the timing
//   records downloaded bin by bin equal to the loop's own copy.
#include <cmath>
#include <cstdint>
#include <cstring>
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
using protocol::Status;
namespace tl = protocol::telemetry;
using test::exchange;
using test::exchange_all;
using test::status_of;

trace::TraceSample sample(std::uint32_t tick, std::uint8_t fault = 0) {
  trace::TraceSample s;
  s.tick = tick;
  s.position_m = 0.001f * static_cast<float>(tick);
  s.valve_code = static_cast<std::int32_t>(tick) * 3;
  s.fault_taken = fault;
  return s;
}

// Wrap-around: after 3N + 5 ticks an armed ring holds exactly the last N.
void ring_wraps() {
  trace::TraceRing<8> r;
  r.record(sample(0));  // idle: ignored
  CHECK(r.size() == 0 && r.phase() == trace::Phase::kIdle);
  CHECK(!r.arm(8, false) && r.phase() == trace::Phase::kIdle);  // post must be < N
  CHECK(!r.trigger());                                         // not armed
  CHECK(r.arm(3, false));
  for (std::uint32_t k = 100; k < 100 + 29; ++k) r.record(sample(k));
  CHECK(r.size() == 8 && r.phase() == trace::Phase::kArmed);
  for (std::size_t i = 0; i < 8; ++i) CHECK(r.at(i).tick == 121 + i && r.at(i).valve_code == int(121 + i) * 3);
  // A fault does not trigger a ring armed without on_fault.
  r.record(sample(129, 7));
  CHECK(r.phase() == trace::Phase::kArmed && r.cause() == trace::TriggerCause::kNone);
}

// Every post count of an 8-record ring, triggered after 20 ticks by
// command: N - 1 - post records before the trigger tick, post after.
void ring_split() {
  for (std::uint32_t post = 0; post < 8; ++post) {
    trace::TraceRing<8> r;
    CHECK(r.arm(post, true));
    for (std::uint32_t k = 0; k < 20; ++k) r.record(sample(k));
    CHECK(r.trigger());
    r.record(sample(20));  // the trigger tick
    for (std::uint32_t k = 21; k < 21 + post; ++k) {
      CHECK(!r.frozen());
      r.record(sample(k));
    }
    CHECK(r.frozen() && r.cause() == trace::TriggerCause::kCommand);
    CHECK(r.size() == 8 && r.trigger_index() == 7 - post);
    CHECK(r.at(r.trigger_index()).tick == 20 && (r.at(r.trigger_index()).flags & trace::kFlagTrigger));
    for (std::size_t i = 0; i < 8; ++i) {
      CHECK(r.at(i).tick == 20 - (7 - post) + i);
      CHECK(((r.at(i).flags & trace::kFlagTrigger) != 0) == (i == r.trigger_index()));
    }
    r.record(sample(99));  // frozen: ignored
    CHECK(r.at(7).tick == 20 + post);
  }
  // A trigger soon after arming: fewer pre-trigger records than asked.
  trace::TraceRing<8> r;
  CHECK(r.arm(2, true));
  r.record(sample(5));
  r.record(sample(6, 9));  // a fault: the trigger tick
  CHECK(r.phase() == trace::Phase::kTriggered && r.cause() == trace::TriggerCause::kFault);
  CHECK(r.post_left() == 2);
  r.record(sample(7));
  r.record(sample(8));
  CHECK(r.frozen() && r.size() == 4 && r.trigger_index() == 1 && r.at(1).fault_taken == 9);
  // Re-arming drops it.
  CHECK(r.arm(0, false) && r.size() == 0 && r.cause() == trace::TriggerCause::kNone);
}

// Every telemetry message survives encode -> parse -> decode with each
// field distinct; the decoders refuse what the layout forbids.
protocol::Frame parsed(const protocol::Wire& w) {
  protocol::FrameParser p;
  protocol::Frame f{};
  int n = 0;
  for (std::size_t i = 0; i < w.size; ++i)
    if (p.push(w.bytes[i]) == protocol::ParseResult::kFrame) f = p.frame(), ++n;
  CHECK(n == 1);
  return f;
}

void codec_round_trips() {
  protocol::TraceArm arm{};
  CHECK(protocol::decode(parsed(protocol::encode(protocol::TraceArm{300, true})), arm) && arm.post_ticks == 300 && arm.on_fault);
  protocol::Frame f = parsed(protocol::encode(protocol::TraceArm{300, true}));
  f.payload[2] = 2;  // flag not 0/1
  CHECK(!protocol::decode(f, arm));
  const protocol::TraceInfo info{7, trace::Phase::kFrozen, trace::TriggerCause::kFault, true, 512, 400, 299, 100, 0, 123456};
  protocol::TraceInfo i{};
  CHECK(protocol::decode(parsed(protocol::encode(info)), i));
  CHECK(i.capture == 7 && i.phase == trace::Phase::kFrozen && i.cause == trace::TriggerCause::kFault && i.on_fault &&
        i.capacity == 512 && i.size == 400 && i.trigger_index == 299 && i.post_ticks == 100 && i.first_tick == 123456);
  f = parsed(protocol::encode(info));
  f.payload[2] = 4;  // unknown phase
  CHECK(!protocol::decode(f, i));
  trace::TraceSample s;
  s.tick = 0xA1B2C3D4u;
  s.position_m = 0.2755f;
  s.setpoint_m = std::nanf("");  // a NaN reaches the host's check intact
  s.valve_code = -123456789;
  s.estimate[0] = 1.5f, s.estimate[1] = -2.5f, s.estimate[2] = 3.25e-3f;
  s.cause_mask = 0x1234, s.status_word = 0x100F, s.fault_taken = 9, s.flags = 3;
  const protocol::Wire w = protocol::encode(protocol::TraceRecord{5, 511, s});
  CHECK(w.size == 6 + 38 && w.bytes[2] == 0xD3);
  protocol::TraceRecord r{};
  CHECK(protocol::decode(parsed(w), r) && r.capture == 5 && r.index == 511);
  CHECK(std::memcmp(&r.sample, &s, sizeof s) == 0);
  protocol::TimingBins b{3, protocol::TimingHistogram::kPeriodLate, 99, 10, 9000, 17, 400, 4, {17, 20, 300, 399}, {1, 2, 3, 93}};
  const protocol::Wire wb = protocol::encode(b);
  CHECK(wb.size == 6 + 44);
  protocol::TimingBins back{};
  CHECK(protocol::decode(parsed(wb), back) && back.n == 4 && back.bin[3] == 399 && back.value[3] == 93 &&
        back.next == 400 && back.histogram == protocol::TimingHistogram::kPeriodLate && back.max == 9000);
  f = parsed(wb);
  f.payload[19] = 5;  // n beyond 4
  CHECK(!protocol::decode(f, back));
  f = parsed(wb);
  f.length = 43;  // length that does not match n
  CHECK(!protocol::decode(f, back));
  protocol::TimingRead q{};
  f = parsed(protocol::encode(protocol::TimingRead{1, protocol::TimingHistogram::kCompute, 5}));
  CHECK(protocol::decode(f, q) && q.from == 5);
  f.payload[2] = 4;  // unknown histogram
  CHECK(!protocol::decode(f, q));
  protocol::TimingSummary sum{};
  CHECK(protocol::decode(parsed(protocol::encode(protocol::TimingSummary{9, 25000, 3, 5, 896})), sum) &&
        sum.snapshot == 9 && sum.reference == 25000 && sum.missed == 3 && sum.bins == 896);
  // Every request type of the group, and nothing else, is the service's.
  for (int t = 0; t < 256; ++t)
    CHECK(app::TelemetryService::handles(static_cast<std::uint8_t>(t)) ==
          (t == 0x50 || t == 0x51 || t == 0x52 || t == 0x53 || t == 0x58 || t == 0x59));
}

const std::int32_t kCode0275 = 590558003;  // 0.275 m on the ideal ADC
constexpr std::uint16_t kActive = supervisor::ControlWord::kRequestActive;

protocol::TickReply tick(FakeBoard& b, App& a, std::uint32_t seq, std::int32_t code, float r_m) {
  protocol::TickReply t{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::Tick{seq, {code, 0, 0, true}, kActive,
                                                                          true, true, r_m})),
                         t));
  return t;
}

protocol::TraceInfo info(FakeBoard& b, App& a) {
  protocol::TraceInfo i{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode_empty(tl::kTraceInfo)), i));
  return i;
}

// Downloads records [0, n) in chunks of `chunk`, checking each frame's capture and index.
std::vector<trace::TraceSample> download(FakeBoard& b, App& a, std::uint16_t capture, std::uint16_t n,
                                         std::uint8_t chunk) {
  std::vector<trace::TraceSample> out;
  for (std::uint16_t i = 0; i < n; i = static_cast<std::uint16_t>(i + chunk)) {
    const std::uint8_t c = static_cast<std::uint8_t>(n - i < chunk ? n - i : chunk);
    const std::vector<protocol::Frame> f = exchange_all(b, a, protocol::encode(protocol::TraceRead{capture, i, c}));
    CHECK(f.size() == c);
    for (std::size_t k = 0; k < f.size(); ++k) {
      protocol::TraceRecord rec{};
      CHECK(protocol::decode(f[k], rec));
      CHECK(rec.capture == capture && rec.index == i + k);
      out.push_back(rec.sample);
    }
  }
  return out;
}

// A QEMU-like board in link mode, configured with the defaults (INIT).
void link_and_configure(FakeBoard& b, App& a) {
  g_app = &a;
  a.start();
  CHECK(status_of(exchange(b, a, protocol::encode_empty(protocol::device::kLinkMode))).status == Status::kOk);
  CHECK(status_of(exchange(b, a, protocol::encode(core::ControllerConfig{}))).status == Status::kOk);
}

bool same_bits(float x, float y) { return std::memcmp(&x, &y, 4) == 0; }

void app_capture() {
  FakeBoard b;
  App a(b);
  link_and_configure(b, a);

  // Idle: nothing held, reads refused with the phase, trigger refused.
  protocol::TraceInfo i = info(b, a);
  CHECK(i.phase == trace::Phase::kIdle && i.size == 0 && i.capacity == app::kTraceDepth && i.capture == 0);
  protocol::StatusReply s = status_of(exchange(b, a, protocol::encode(protocol::TraceRead{0, 0, 1})));
  CHECK(s.status == protocol::kBadState && s.detail == 0);
  CHECK(status_of(exchange(b, a, protocol::encode_empty(tl::kTraceTrigger))).status == protocol::kBadState);
  s = status_of(exchange(b, a, protocol::encode(protocol::TraceArm{app::kTraceDepth, false})));
  CHECK(s.status == Status::kBadValue && s.detail == 1 && a.telemetry().capture() == 0);

  // Armed for 100 post-trigger ticks; 700 ticks (the ring wraps), with a
  // setpoint that changes every tick so every record is distinct.
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::TraceArm{100, true}))).status == Status::kOk);
  std::vector<protocol::TickReply> sent;
  std::uint32_t seq = 0;
  auto run = [&](int n, std::int32_t code) {
    for (int k = 0; k < n; ++k, ++seq)
      sent.push_back(tick(b, a, seq, code + static_cast<std::int32_t>(seq % 7) * 2000,
                          0.275f + 0.000001f * static_cast<float>(seq % 5)));
  };
  run(700, kCode0275);
  CHECK(a.state() == State::kActive);
  i = info(b, a);
  CHECK(i.phase == trace::Phase::kArmed && i.size == app::kTraceDepth && i.capture == 1);
  CHECK(i.first_tick == 700 - app::kTraceDepth);
  // Not frozen: no download.
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::TraceRead{1, 0, 1}))).status == protocol::kBadState);
  CHECK(status_of(exchange(b, a, protocol::encode_empty(tl::kTraceTrigger))).status == Status::kOk);
  run(1, kCode0275);  // the trigger tick: seq 700
  i = info(b, a);
  CHECK(i.phase == trace::Phase::kTriggered && i.post_left == 100 && i.cause == trace::TriggerCause::kCommand);
  run(150, kCode0275);  // 100 of them recorded
  i = info(b, a);
  CHECK(i.phase == trace::Phase::kFrozen && i.size == app::kTraceDepth);
  CHECK(i.trigger_index == app::kTraceDepth - 1 - 100 && i.first_tick == 700u - i.trigger_index);

  // Refusals: stale capture, beyond the end, count 0 or above 16.
  s = status_of(exchange(b, a, protocol::encode(protocol::TraceRead{0, 0, 1})));
  CHECK(s.status == Status::kBadValue && s.detail == 2);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::TraceRead{1, 510, 3}))).detail == 3);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::TraceRead{1, 0, 0}))).detail == 3);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::TraceRead{1, 0, 17}))).detail == 3);

  // Chunks of 16 and of 7 reassemble the same records, and each equals
  // what the tick reply of that tick said (valve code, estimates and
  // setpoint bit for bit, status word, fault).
  const std::vector<trace::TraceSample> got = download(b, a, 1, i.size, 16);
  const std::vector<trace::TraceSample> got7 = download(b, a, 1, i.size, 7);
  CHECK(got.size() == app::kTraceDepth && got7.size() == got.size());
  CHECK(std::memcmp(got.data(), got7.data(), got.size() * sizeof(trace::TraceSample)) == 0);
  int mismatches = 0;
  for (std::size_t k = 0; k < got.size(); ++k) {
    const trace::TraceSample& r = got[k];
    const protocol::TickReply& t = sent[i.first_tick + k];
    const bool ok = r.tick == i.first_tick + k && r.valve_code == t.valve_code &&
                    same_bits(r.setpoint_m, t.setpoint_m) && same_bits(r.estimate[0], t.estimate[0]) &&
                    same_bits(r.estimate[1], t.estimate[1]) && same_bits(r.estimate[2], t.estimate[2]) &&
                    r.status_word == t.status_word &&
                    r.fault_taken == static_cast<std::uint8_t>(t.fault_taken) &&
                    ((r.flags & trace::kFlagEnabled) != 0) == t.valve_enabled &&
                    ((r.flags & trace::kFlagTrigger) != 0) == (k == i.trigger_index);
    if (!ok) ++mismatches;
  }
  CHECK(mismatches == 0);
  // y is the converted code of that tick (ideal ADC).
  const std::int32_t code_k = kCode0275 + static_cast<std::int32_t>((i.first_tick + 3) % 7) * 2000;
  CHECK(same_bits(got[3].position_m, hal::counts_to_metres(code_k, hal::kIdealAdc)));

  // Armed to trigger on a fault, 10 post-trigger ticks: a code outside the
  // converter range trips the position monitor; the trigger tick holds it.
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::TraceArm{10, true}))).status == Status::kOk);
  CHECK(info(b, a).size == 0);
  run(40, kCode0275);
  const protocol::TickReply fault = tick(b, a, seq++, -5, 0.275f);
  CHECK(fault.fault_taken == supervisor::FaultCode::kPositionRange);
  for (int k = 0; k < 20; ++k) tick(b, a, seq++, kCode0275, 0.275f);
  i = info(b, a);
  CHECK(i.phase == trace::Phase::kFrozen && i.cause == trace::TriggerCause::kFault && i.capture == 2);
  CHECK(i.size == 51 && i.trigger_index == 40);
  const std::vector<trace::TraceSample> f = download(b, a, 2, i.size, 16);
  CHECK(f[40].fault_taken == static_cast<std::uint8_t>(supervisor::FaultCode::kPositionRange));
  CHECK((f[40].cause_mask & supervisor::fault_bit(supervisor::FaultCode::kPositionRange)) != 0);
  CHECK(static_cast<State>(f[40].status_word & supervisor::StatusWord::kStateMask) == State::kFaultReaction);
  CHECK((f[39].flags & trace::kFlagEnabled) && !(f[40].flags & trace::kFlagEnabled));
  // The ticks after the trigger are not in the ring once it is frozen.
  CHECK(f[50].tick == f[40].tick + 10);
}

// The timing records, downloaded bin by bin from one snapshot, equal the
// loop's own copy; a read of another snapshot is refused.
void app_timing() {
  FakeBoard b;
  App a(b);
  link_and_configure(b, a);
  {
    const protocol::StatusReply s = status_of(exchange(
        b, a, protocol::encode(protocol::TimingRead{1, protocol::TimingHistogram::kLatency, 0})));
    CHECK(s.status == Status::kBadValue && s.detail == 2);  // no snapshot yet
  }
  // Latencies 0..299 counts and periods of 16000 +/- k (16 MHz clock).
  for (std::uint32_t k = 0; k < 300; ++k) {
    b.clock += 16000 + (k % 2 ? k : 0u) - (k % 2 ? 0u : k / 3);
    b.due_lag = k;
    tick(b, a, k, kCode0275, 0.275f);
  }
  protocol::TimingSummary sum{};
  CHECK(protocol::decode(exchange(b, a, protocol::encode_empty(tl::kTimingSnapshot)), sum));
  CHECK(sum.snapshot == 1 && sum.reference == 16000 && sum.bins == timing::LogBins<5>::kCount && sum.sub_bits == 5);
  const timing::TimingSnapshot own = a.timing().read();
  const timing::HistogramData<>* want[4] = {&own.latency, &own.period.early, &own.period.late, &own.compute};
  for (std::uint8_t h = 0; h < 4; ++h) {
    timing::HistogramData<> got{};
    std::uint16_t from = 0;
    int frames = 0;
    while (from < sum.bins) {
      protocol::TimingBins r{};
      CHECK(protocol::decode(exchange(b, a, protocol::encode(protocol::TimingRead{
                                                sum.snapshot, static_cast<protocol::TimingHistogram>(h), from})),
                             r));
      CHECK(r.from == from && r.next > from && r.snapshot == 1);
      for (std::uint8_t k = 0; k < r.n; ++k) got.bins[r.bin[k]] = r.value[k];
      got.count = r.count, got.min = r.min, got.max = r.max;
      from = r.next;
      ++frames;
    }
    CHECK(std::memcmp(&got, want[h], sizeof got) == 0);
    if (h == 0) CHECK(got.count == 300 && got.min == 0 && got.max == 299 && frames > 1);
  }
  CHECK(own.period.count() == 299);
  // A second snapshot: the first one's number is refused.
  CHECK(protocol::decode(exchange(b, a, protocol::encode_empty(tl::kTimingSnapshot)), sum));
  CHECK(sum.snapshot == 2);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::TimingRead{1, protocol::TimingHistogram::kCompute, 0})))
            .detail == 2);
  CHECK(status_of(exchange(b, a, protocol::encode(protocol::TimingRead{2, protocol::TimingHistogram::kCompute, 896})))
            .detail == 4);
  // A damaged request: bad frame, nothing else.
  protocol::Wire w = protocol::encode_empty(tl::kTimingSnapshot);
  w = protocol::encode_frame(w.bytes[2], w.bytes, 1);
  CHECK(status_of(exchange(b, a, w)).status == Status::kBadFrame);
}

}  // namespace

extern "C" void aquaservo_on_tick() {
  if (g_app != nullptr) g_app->tick();
}

int main() {
  ring_wraps();
  ring_split();
  codec_round_trips();
  app_capture();
  app_timing();
  return test::finish("test_trace_capture");
}
