// The host end of the telemetry messages (protocol telemetry group,
// firmware/protocol/.../telemetry_messages.h): arm and trigger the
// target's trace capture, download it record by record (a lost or garbled
// frame is asked for again), and download the loop's timing records. Every
// field the target reports is checked; a target that reports an impossible
// value or contradicts itself ends the session with a one-line reason.
// Host-only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/pil_session.h"
#include "aquaservo/plant_sim/trace.h"
#include "aquaservo/protocol/telemetry_codec.h"
#include "aquaservo/timing/timing_recorder.h"

namespace aquaservo::plant_sim {

/// A downloaded trace capture.
struct TraceCapture {
  protocol::TraceInfo info{};                ///< as the target reported it when frozen
  std::vector<trace::TraceSample> records;   ///< oldest first; [info.trigger_index] is the trigger tick
  int rerequested = 0;                       ///< records asked for again (lost or garbled frames)
  int frames = 0;                            ///< record frames received
};

/// The target's timing records, downloaded from one consistent copy.
struct TimingDownload {
  protocol::TimingSummary summary{};
  /// What the target's copy held, in the host's 5-bit layout: exactly, or
  /// (a target with fewer sub-bucket bits, the Cortex-M0 image) each of
  /// its bins on the host bin of the same lower edge.
  timing::TimingSnapshot records{};
  int frames = 0;                    ///< bin frames received
};

/// Checks a trace info reply: a capacity 1..32768, counts inside it, and
/// (frozen) a trigger index that matches the split. False with a reason.
bool check_trace_info(const protocol::TraceInfo& i, std::string& why);

/// Checks one record: finite bounded values (positions within 10 m,
/// estimates within 1e4), a valve code inside the DAC's codes, a known
/// state and no undefined status bits, known fault code, cause bits and
/// flags. False with a one-line reason.
bool check_trace_record(const trace::TraceSample& s, const hal::DacScale& dac, std::string& why);

/// Client over a session whose hello passed (hello: its checked reply).
class TelemetryClient {
 public:
  TelemetryClient(PilSession& s, const protocol::HelloReply& hello) : s_(s), hello_(hello) {}

  /// Arms the capture: post_ticks after the trigger tick; on_fault: a
  /// fault triggers too.
  bool arm(std::uint16_t post_ticks, bool on_fault);
  /// The master's trigger (taken by the target's next tick).
  bool trigger();
  /// Where the capture is (checked).
  bool info(protocol::TraceInfo& out);
  /// Downloads a frozen capture; waits up to wait_ms for it to freeze,
  /// keeping the link alive with heartbeats meanwhile. Records are read one
  /// per request (heartbeats between); one that does not arrive (lost, or dropped for its
  /// CRC) is asked for again, up to 4 times.
  bool download(TraceCapture& out, int wait_ms);
  /// Takes a timing snapshot on the target and downloads its four histograms.
  bool timing(TimingDownload& out);

  /// Reason of the last failure (the session's).
  const std::string& error() const { return s_.error(); }

 private:
  bool keepalive();
  bool read_chunk(std::uint16_t capture, std::uint16_t from, std::uint8_t count, TraceCapture& out,
                  std::vector<bool>& have);
  bool read_histogram(const protocol::TimingSummary& sum, protocol::TimingHistogram h,
                      timing::HistogramData<>& out, int& frames);

  PilSession& s_;
  protocol::HelloReply hello_;
  long long last_heartbeat_ms_ = 0;
};

/// The run CSV's rows for a capture (write_csv() then writes it exactly as
/// `aquasim run --csv` does): t = tick x Ts, r, y and xh1..3 as recorded
/// (firmware floats), u = the valve code through the board's DAC scaling
/// (as a PIL run applies it), 0 V on ticks with the enable off; the plant's
/// true state is unknown on a board, so x1 = y, x2 = xh2, x3 = xh3. The
/// supervised fields (state, status word, fault taken) are filled too.
Trace capture_trace(const TraceCapture& c, const hal::DacScale& dac);

}  // namespace aquaservo::plant_sim
