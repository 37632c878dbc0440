// The host does not trust what a target's telemetry reports: the target
// application itself (FirmwareApp over the host board double) serves the
// link behind a pty, and a filter between it and the pty changes its
// telemetry replies: a record's valve code, estimate, tick, state, capture
// number; the info's trigger index; a timing bin; a duplicate that
// differs. Each lying session must end with a one-line reason naming what
// was wrong and no capture. A frame dropped or garbled (bad CRC) on the
// way must instead be asked for again and the download must succeed, with
// every record equal to the honest session's.
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <utility>

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/plant_sim/telemetry_client.h"
#include "check.h"
#include "fake_board.h"
#include "raw_pty.h"

namespace {

using namespace aquaservo;
using test::FakeBoard;
using App = app::FirmwareApp<FakeBoard>;
App* g_app = nullptr;
namespace tl = protocol::telemetry;

// Rewrites (or drops: return false) one reply frame; n counts the frames
// of that type seen so far.
using Filter = std::function<bool(protocol::Frame& f, int n)>;

struct Lie {
  const char* name;
  Filter filter;
  const char* expect;  // substring of the error; nullptr: the download must pass
  bool rerequest;      // a passing download must have asked again
};

void serve(int fd, const Filter& filter, std::atomic<bool>& stop) {
  FakeBoard b;
  App a(b);
  g_app = &a;
  a.start();
  int seen[256] = {};
  while (!stop) {
    pollfd pf{fd, POLLIN, 0};
    if (::poll(&pf, 1, 10) <= 0) continue;
    std::uint8_t buf[256];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) continue;
    b.rx.assign(buf, buf + n);
    b.rx_pos = 0;
    b.tx.clear();
    b.clock += 16000;  // the board double's time: one tick per read, no link silence
    a.poll();
    protocol::FrameParser p;
    for (std::uint8_t byte : b.tx) {
      if (p.push(byte) != protocol::ParseResult::kFrame) continue;
      protocol::Frame f = p.frame();
      if (!filter(f, seen[f.type]++)) continue;
      protocol::Wire w = protocol::encode_frame(f.type, f.payload, f.length);
      if (f.version == 0xEE && w.size > 0) w.bytes[w.size - 1] ^= 0x01;  // marker: send with a broken CRC
      for (std::size_t off = 0; off < w.size;) {
        const ssize_t k = ::write(fd, w.bytes + off, w.size - off);
        if (k <= 0) break;
        off += static_cast<std::size_t>(k);
      }
    }
  }
  g_app = nullptr;
}

// Edits every reply frame of type `type` (or only number `which` of
// them): decoded as Msg, edited, encoded back in place.
template <class Msg>
Filter edit_of(std::uint8_t type, std::function<void(Msg&)> edit, int which = -1) {
  return [type, edit, which](protocol::Frame& f, int n) {
    if (f.type != type || (which >= 0 && n != which)) return true;
    Msg m{};
    CHECK(protocol::decode(f, m));
    edit(m);
    const protocol::Wire w = protocol::encode(m);
    std::memcpy(f.payload, w.bytes + protocol::kHeaderBytes, f.length);
    return true;
  };
}

// Edits one field of every record frame (or of record number `which`).
Filter record_edit(std::function<void(protocol::TraceRecord&)> edit, int which = -1) {
  return edit_of<protocol::TraceRecord>(std::uint8_t(tl::kTraceRecord), std::move(edit), which);
}

struct Outcome {
  std::string error;
  plant_sim::TraceCapture capture;
};

Outcome run_against(const Filter& filter) {
  test::RawPty pty;
  std::atomic<bool> stop{false};
  std::thread t([&] { serve(pty.master, filter, stop); });
  Outcome out;
  plant_sim::PilLink link{plant_sim::PilLink::Kind::kSerial, pty.name};
  link.connect_timeout_ms = 3000;
  plant_sim::PilTarget target;
  if (!target.open(link, false, out.error)) {
    stop = true;
    t.join();
    return out;
  }
  plant_sim::PilSession& s = target.session();
  plant_sim::TelemetryClient c(s, target.hello());
  const std::int32_t code = 590558003;  // 0.275 m on the ideal ADC
  bool ok = s.link_mode() && s.configure(core::ControllerConfig{}) && c.arm(10, false);
  protocol::TickReply r{};
  for (std::uint32_t k = 0; ok && k < 40; ++k) {
    ok = s.tick({k, {code, 0, 0, true}, supervisor::ControlWord::kRequestActive, true, true, 0.275f}, r);
    if (ok && k == 19) ok = c.trigger();
  }
  plant_sim::TimingDownload td;
  if (ok) ok = c.download(out.capture, 500) && c.timing(td);
  if (!ok) out.error = s.error();
  stop = true;
  t.join();
  return out;
}

}  // namespace

extern "C" void aquaservo_on_tick() {
  if (g_app != nullptr) g_app->tick();
}

int main() {
  const auto pass = [](protocol::Frame&, int) { return true; };
  const Lie lies[] = {
      {"honest", pass, nullptr, false},
      {"record lost", [](protocol::Frame& f, int n) { return !(f.type == std::uint8_t(tl::kTraceRecord) && n == 5); },
       nullptr, true},
      {"record garbled",
       [](protocol::Frame& f, int n) {
         if (f.type == std::uint8_t(tl::kTraceRecord) && n == 7) f.version = 0xEE;
         return true;
       },
       nullptr, true},
      {"valve code INT32_MIN", record_edit([](auto& r) { r.sample.valve_code = std::numeric_limits<std::int32_t>::min(); }),
       "valve code -2147483648 outside", false},
      {"NaN estimate", record_edit([](auto& r) { r.sample.estimate[2] = std::nanf(""); }), "estimate of nan", false},
      {"setpoint 20 m", record_edit([](auto& r) { r.sample.setpoint_m = 20.0f; }), "setpoint of 20 m", false},
      {"position inf", record_edit([](auto& r) { r.sample.position_m = INFINITY; }), "position of inf", false},
      {"tick out of sequence", record_edit([](auto& r) { r.sample.tick += 1; }, 3), "expected", false},
      {"unknown state", record_edit([](auto& r) { r.sample.status_word = 0x0005; }), "status word 0x0005", false},
      {"unknown fault", record_edit([](auto& r) { r.sample.fault_taken = 99; }), "unknown fault code 99", false},
      {"cause bit beyond the codes", record_edit([](auto& r) { r.sample.cause_mask = 0x8000; }), "cause bits", false},
      {"undefined flag", record_edit([](auto& r) { r.sample.flags |= 0x80; }), "flags 0x8", false},
      {"trigger flag moved", record_edit([](auto& r) { r.sample.flags ^= trace::kFlagTrigger; }, 2), "trigger flag",
       false},
      {"another capture", record_edit([](auto& r) { r.capture = 7; }), "of capture 7", false},
      {"index beyond the capture", record_edit([](auto& r) { r.index = 400; }), "record 400 of capture", false},
      {"info: trigger index", edit_of<protocol::TraceInfo>(std::uint8_t(tl::kTraceInfoReply), [](auto& i) {
         if (i.phase == trace::Phase::kFrozen) i.trigger_index = 0;
       }),
       "frozen capture", false},
      {"timing: a bin altered", edit_of<protocol::TimingBins>(std::uint8_t(tl::kTimingBins), [](auto& b) {
         if (b.histogram == protocol::TimingHistogram::kCompute && b.n > 0) b.value[0] += 1;
       }),
       "sum to", false},
      {"timing: no progress",
       edit_of<protocol::TimingBins>(std::uint8_t(tl::kTimingBins), [](auto& b) { b.next = b.from; }),
       "answered bins", false},
  };
  Outcome honest;
  for (const Lie& lie : lies) {
    const Outcome o = run_against(lie.filter);
    std::printf("%-28s -> %s (%d asked again)\n", lie.name, o.error.empty() ? "accepted" : o.error.c_str(),
                o.capture.rerequested);
    if (lie.expect == nullptr) {
      CHECK(o.error.empty());
      CHECK(o.capture.records.size() == 31 && o.capture.info.trigger_index == 20);
      CHECK((o.capture.rerequested > 0) == lie.rerequest);
      if (honest.capture.records.empty()) honest = o;
      CHECK(std::memcmp(o.capture.records.data(), honest.capture.records.data(),
                        31 * sizeof(trace::TraceSample)) == 0);
    } else {
      CHECK(o.error.find(lie.expect) != std::string::npos);
      CHECK(o.error.find("session refused") != std::string::npos);
    }
  }
  return test::finish("test_telemetry_liar");
}
