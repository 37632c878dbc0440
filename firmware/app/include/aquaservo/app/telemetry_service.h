// The board's side of the telemetry messages (protocol telemetry group,
// 0x50..0x5F): the trace capture ring fed by every supervised tick, and
// the download of the loop's timing records from a consistent copy.
// Nothing here changes the device state, the setpoint, the configuration
// or the valve outputs; a refused request changes nothing at all.
#pragma once

#include <cstddef>
#include <cstdint>

#include "aquaservo/app/step_scalar.h"
#include "aquaservo/protocol/device_messages.h"
#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/protocol/telemetry_codec.h"
#include "aquaservo/supervisor/tick_io.h"
#include "aquaservo/timing/timing_recorder.h"
#include "aquaservo/trace/trace_ring.h"

namespace aquaservo::app {

// kTimingRead's histogram numbers are the recorder's parts (part_of()).
static_assert(int(protocol::TimingHistogram::kLatency) == int(timing::TimingRecorder::Part::kLatency) &&
              int(protocol::TimingHistogram::kPeriodEarly) == int(timing::TimingRecorder::Part::kPeriodEarly) &&
              int(protocol::TimingHistogram::kPeriodLate) == int(timing::TimingRecorder::Part::kPeriodLate) &&
              int(protocol::TimingHistogram::kCompute) == int(timing::TimingRecorder::Part::kCompute));

/// Ticks the target's trace capture holds (trace::kTargetDepth).
inline constexpr std::size_t kTraceDepth = trace::kTargetDepth;

/// Trace capture and timing download for one FirmwareApp, with a ring of
/// kDepth ticks and the loop's timing Recorder (the board's sizes,
/// hal::MemorySizes). record() runs in the tick; handle() in the main
/// context (it masks the tick where it touches what the tick writes).
template <std::size_t kDepth = kTraceDepth, class Recorder = timing::TimingRecorder>
class BasicTelemetryService {
 public:
  /// The ring type (capacity kDepth).
  using Ring = trace::TraceRing<kDepth>;

  /// True when type is a telemetry request this service answers.
  static constexpr bool handles(std::uint8_t type) { return protocol::telemetry::is_request(type); }

  /// Records one supervised tick of loop (its outputs out, the status word
  /// the link reports). Tick context; O(1). Idle or frozen it is one load
  /// and a branch inline; recording is out of line so that the tick path
  /// keeps its shape (tick_supervised stays inlined into the tick entry,
  /// the ring's fill is a leaf beside the supervisor's step on the stack).
  template <class Loop>
  void record(const Loop& loop, const supervisor::TickOutputs& out, std::uint16_t status_word) {
    if (ring_.recording()) record_now(loop, out, status_word);
  }

  /// Answers one telemetry request on board's link (every request gets its
  /// replies: kStatus, an info or summary, or `count` records). timing:
  /// the loop's live records. Main context.
  template <class B>
  void handle(const protocol::Frame& f, B& board, const Recorder& timing) {
    namespace t = protocol::telemetry;
    const protocol::Type type = static_cast<protocol::Type>(f.type);
    if (type == t::kTraceArm) return on_arm(f, board);
    if (type == t::kTraceRead) return on_read(f, board);
    if (type == t::kTimingRead) return on_timing_read(f, board);
    if (f.length != 0) return status(board, f.type, protocol::Status::kBadFrame, 0);
    if (type == t::kTraceTrigger) {
      board.mask_ticks(true);
      const bool ok = ring_.trigger();
      board.mask_ticks(false);
      return status(board, f.type, ok ? protocol::Status::kOk : protocol::kBadState,
                    static_cast<std::uint8_t>(ring_.phase()));
    }
    if (type == t::kTraceInfo) {
      board.mask_ticks(true);
      const protocol::TraceInfo i = info();
      board.mask_ticks(false);
      return send(board, protocol::encode(i));
    }
    // kTimingSnapshot: a copy off the stack (14 KB at 5 sub-bucket bits), one histogram at
    // a time, each consistent in itself (the recorder's sequence counter;
    // the tick never waits). On a board timing its own ticks one
    // histogram's copy (about 3 600 instructions, under 0.3 ms at 16 MHz)
    // must fit between two ticks: after a first attempt that a tick
    // overran, each attempt starts right after a tick (the sequence moved;
    // at most two periods' wait). A tick may fall between two histograms,
    // so their counts may differ by the ticks the copy spanned. Refused as
    // busy, never a hang, if 8 attempts in a row were overrun.
    snapshot_taken_ = false;  // until every part is copied
    for (std::uint8_t h = 0; h < static_cast<std::uint8_t>(protocol::TimingHistogram::kCount); ++h) {
      const auto which = static_cast<protocol::TimingHistogram>(h);
      if (!copy_part(board, timing, which, pick(snapshot_, which)))
        return status(board, f.type, protocol::Status::kBusy, h);
    }
    snapshot_.missed = timing.missed();
    snapshot_.period.reference = timing.period_reference();
    ++snapshot_id_;
    snapshot_taken_ = true;
    send(board, protocol::encode(protocol::TimingSummary{
                    snapshot_id_, snapshot_.period.reference, snapshot_.missed, kSubBits,
                    static_cast<std::uint16_t>(Bins::kCount)}));
  }

  /// The capture (for tests and the shell).
  const Ring& ring() const { return ring_; }
  /// Number of the present capture (+1 per accepted arm).
  std::uint16_t capture() const { return capture_; }

 private:
  // The binning of the histograms served: the recorder's own (the summary
  // tells the host its sub-bucket bits).
  using Bins = typename Recorder::Histogram::Bins;
  static constexpr std::uint8_t kSubBits = Recorder::kSubBucketBits;
  static_assert(Bins::kSub == 1u << kSubBits);

  template <class Loop>
  [[gnu::noinline]] void record_now(const Loop& loop, const supervisor::TickOutputs& out,
                                    std::uint16_t status_word) {
    ring_.record_with([&](trace::TraceSample& s) {
      s.tick = loop.supervised_ticks() - 1u;
      s.position_m = as_float(loop.last_measurement().position_m);
      s.setpoint_m = out.setpoint_m;  // what the supervisor decided (the run CSV's r, the tick reply's)
      s.valve_code = loop.last_valve_code();
      for (int i = 0; i < 3; ++i) s.estimate[i] = as_float(loop.last_command().estimate(i, 0));
      s.cause_mask = static_cast<std::uint16_t>(out.cause_mask);
      s.status_word = status_word;
      s.fault_taken = static_cast<std::uint8_t>(out.fault_taken);
      s.flags = loop.valve_enabled() ? trace::kFlagEnabled : std::uint8_t{0};
    });
  }

  protocol::TraceInfo info() const {
    const std::size_t n = ring_.size();
    return {capture_,
            ring_.phase(),
            ring_.cause(),
            ring_.on_fault(),
            static_cast<std::uint16_t>(Ring::kCapacity),
            static_cast<std::uint16_t>(n),
            static_cast<std::uint16_t>(ring_.trigger_index()),
            static_cast<std::uint16_t>(ring_.post_ticks()),
            static_cast<std::uint16_t>(ring_.post_left()),
            n > 0 ? ring_.at(0).tick : 0u};
  }

  template <class B>
  void on_arm(const protocol::Frame& f, B& board) {
    protocol::TraceArm a{};
    if (!protocol::decode(f, a)) return status(board, f.type, protocol::Status::kBadFrame, 0);
    if (a.post_ticks >= Ring::kCapacity)
      return status(board, f.type, protocol::Status::kBadValue,
                    static_cast<std::uint8_t>(protocol::TelemetryRefusal::kPostTicks));
    board.mask_ticks(true);
    ring_.arm(a.post_ticks, a.on_fault);
    ++capture_;
    board.mask_ticks(false);
    status(board, f.type, protocol::Status::kOk, 0);
  }

  // A frozen capture only: nothing writes it, so no masking.
  template <class B>
  void on_read(const protocol::Frame& f, B& board) {
    protocol::TraceRead q{};
    if (!protocol::decode(f, q)) return status(board, f.type, protocol::Status::kBadFrame, 0);
    if (!ring_.frozen())
      return status(board, f.type, protocol::kBadState, static_cast<std::uint8_t>(ring_.phase()));
    if (q.capture != capture_)
      return status(board, f.type, protocol::Status::kBadValue,
                    static_cast<std::uint8_t>(protocol::TelemetryRefusal::kCapture));
    if (q.count == 0 || q.count > protocol::kMaxTraceReadCount ||
        std::size_t{q.index} + q.count > ring_.size())
      return status(board, f.type, protocol::Status::kBadValue,
                    static_cast<std::uint8_t>(protocol::TelemetryRefusal::kRange));
    for (std::uint16_t i = 0; i < q.count; ++i) {
      const std::uint16_t k = static_cast<std::uint16_t>(q.index + i);
      send(board, protocol::encode(protocol::TraceRecord{capture_, k, ring_.at(k)}));
    }
  }

  template <class B>
  void on_timing_read(const protocol::Frame& f, B& board) {
    protocol::TimingRead q{};
    if (!protocol::decode(f, q)) return status(board, f.type, protocol::Status::kBadFrame, 0);
    if (!snapshot_taken_ || q.snapshot != snapshot_id_)
      return status(board, f.type, protocol::Status::kBadValue,
                    static_cast<std::uint8_t>(protocol::TelemetryRefusal::kCapture));
    if (q.from >= Bins::kCount)
      return status(board, f.type, protocol::Status::kBadValue,
                    static_cast<std::uint8_t>(protocol::TelemetryRefusal::kHistogram));
    const typename Recorder::Histogram& h = pick(snapshot_, q.histogram);
    protocol::TimingBins b{};
    b.snapshot = snapshot_id_;
    b.histogram = q.histogram;
    b.count = h.count;
    b.min = h.min;
    b.max = h.max;
    b.from = q.from;
    std::size_t i = q.from;
    for (; i < Bins::kCount && b.n < protocol::kMaxTimingPairs; ++i) {
      if (h.bins[i] == 0) continue;
      b.bin[b.n] = static_cast<std::uint16_t>(i);
      b.value[b.n] = h.bins[i];
      ++b.n;
    }
    b.next = static_cast<std::uint16_t>(i);
    send(board, protocol::encode(b));
  }

  template <class B>
  static bool copy_part(B& board, const Recorder& timing, protocol::TimingHistogram which,
                        typename Recorder::Histogram& out) {
    const auto part = part_of(which);
    if (timing.try_read_part(part, out)) return true;
    const std::uint32_t period = board.timestamp_hz() / 1000u;
    for (int attempt = 1; attempt < 8; ++attempt) {
      const std::uint32_t s0 = timing.sequence();
      const std::uint32_t t0 = board.timestamp();
      while (timing.sequence() == s0 && board.timestamp() - t0 < 2u * period) {
      }
      if (timing.try_read_part(part, out)) return true;
    }
    return false;
  }

  // One histogram of a snapshot (const or not): kTimingRead numbers them
  // as the recorder's parts.
  template <class Snapshot>
  static auto& pick(Snapshot& snap, protocol::TimingHistogram h) {
    return Recorder::histogram(snap, part_of(h));
  }
  static constexpr timing::TimingPart part_of(protocol::TimingHistogram h) {
    return static_cast<timing::TimingPart>(h);
  }

  template <class B>
  static void status(B& board, std::uint8_t request, protocol::Status s, std::uint8_t detail) {
    send(board, protocol::encode(protocol::StatusReply{static_cast<protocol::Type>(request), s, detail}));
  }
  template <class B>
  static void send(B& board, const protocol::Wire& w) {
    board.serial_write(w.bytes, w.size);
  }

  Ring ring_{};
  std::uint16_t capture_ = 0;
  typename Recorder::Snapshot snapshot_{};  // the copy kTimingRead serves (static storage)
  std::uint16_t snapshot_id_ = 0;
  bool snapshot_taken_ = false;
};

/// The telemetry of a board with the default sizes (512 ticks, 5 sub-bucket bits).
using TelemetryService = BasicTelemetryService<>;

}  // namespace aquaservo::app
