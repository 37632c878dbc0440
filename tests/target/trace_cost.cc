// Bare-metal count of the instructions the trace capture adds to one
// supervised tick on the Cortex-M4F (TelemetryService::record, as the
// application calls it after the loop's tick), between two marker calls:
//   1 capture idle (not armed, or frozen): the inline phase check;
//   2 armed, recording a tick: the out-of-line fill of the 36-byte record
//     from the loop's accessors and the ring's bookkeeping;
//   3 the trigger tick (a fault, armed with on_fault): bookkeeping of the trigger;
//   4 (main context) the timing snapshot request: the copy of the 14 KB
//     records, one histogram (a quarter) at a time between two ticks.
// tests/target/trace_cost.sh builds it and counts under QEMU.
#include "aquaservo/app/telemetry_service.h"
#include "semihosting.h"
using namespace aquaservo;
extern "C" [[gnu::noinline, gnu::used]] void mark_begin() { asm volatile(""); }
extern "C" [[gnu::noinline, gnu::used]] void mark_end() { asm volatile(""); }

namespace {

// The loop's accessors record() reads, with the shapes ControlLoop has.
struct Estimate {
  float x[3];
  float estimate(int i, int) const { return x[i]; }
};
struct Measurement {
  float position_m;
};
struct FakeLoop {
  std::uint32_t ticks = 0;
  Measurement m{0.28f};
  std::int32_t code = 1234;
  Estimate e{{0.28f, 1e-4f, 0.0f}};
  bool enabled = true;
  std::uint32_t supervised_ticks() const { return ticks; }
  const Measurement& last_measurement() const { return m; }
  std::int32_t last_valve_code() const { return code; }
  const Estimate& last_command() const { return e; }
  bool valve_enabled() const { return enabled; }
};

[[gnu::noinline]] void tick(app::TelemetryService& t, const FakeLoop& l, const supervisor::TickOutputs& o) {
  t.record(l, o, o.status_word);
}

void measured(app::TelemetryService& t, const FakeLoop& l, const supervisor::TickOutputs& o) {
  mark_begin();
  tick(t, l, o);
  mark_end();
}

// Arms the service's ring through its link request, as the host does.
struct NullBoard {
  void mask_ticks(bool) {}
  void serial_write(const std::uint8_t*, std::size_t) {}
  std::uint32_t timestamp_hz() const { return 25000000; }
  std::uint32_t timestamp() const { return 0; }
};

protocol::Frame frame_of(const protocol::Wire& w) {
  protocol::Frame f{};
  f.type = w.bytes[2];
  f.length = w.bytes[3];
  for (std::size_t i = 0; i < f.length; ++i) f.payload[i] = w.bytes[protocol::kHeaderBytes + i];
  return f;
}

}  // namespace

int main() {
  static app::TelemetryService t;
  static timing::TimingRecorder rec;
  static FakeLoop loop;
  NullBoard b;
  supervisor::TickOutputs out{};
  out.status_word = 0x100F;
  out.setpoint_m = 0.28f;
  loop.ticks = 1;
  measured(t, loop, out);  // 1: idle
  t.handle(frame_of(protocol::encode(protocol::TraceArm{100, true})), b, rec);
  for (; loop.ticks < 1000; ++loop.ticks) tick(t, loop, out);  // the ring wraps
  measured(t, loop, out);  // 2: armed, recording
  ++loop.ticks;
  out.fault_taken = supervisor::FaultCode::kFollowingError;
  measured(t, loop, out);  // 3: the trigger tick
  const protocol::Frame snap = frame_of(protocol::encode_empty(protocol::telemetry::kTimingSnapshot));
  mark_begin();
  t.handle(snap, b, rec);  // 4: the timing snapshot
  mark_end();
  semi::exit();
}
