#include "aquaservo/plant_sim/telemetry_client.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "aquaservo/core/config.h"
#include "aquaservo/core/model.h"
#include "aquaservo/hal/converters.h"
#include "aquaservo/plant_sim/pil_checks.h"
#include "aquaservo/protocol/device_codec.h"
#include "aquaservo/supervisor/device_state.h"
#include "aquaservo/supervisor/fault_code.h"

namespace aquaservo::plant_sim {

namespace {

std::string line(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[240];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

std::string hex(const char* fmt, unsigned v) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

bool finite_within(float v, double bound) {
  return std::isfinite(v) && std::fabs(static_cast<double>(v)) <= bound;
}

long long now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Records asked for per request: one. The session's wait returns at the
// first frame it wants and drops what else one read brought (as every
// request/reply of the link expects), so several replies to one request
// could be dropped unseen; one record per request also keeps a board's
// main loop from being busy sending for long (44 B, 3.8 ms at 115 200 Bd),
// with a heartbeat every 10 ms in between for its link monitor.
constexpr std::size_t kChunk = 1;
static_assert(kChunk <= protocol::kMaxTraceReadCount);

// Every status-word bit the supervisor and the link define.
constexpr std::uint16_t kStatusDefined =
    supervisor::StatusWord::kStateMask | supervisor::StatusWord::kCausePresent |
    supervisor::StatusWord::kRampRunning | supervisor::StatusWord::kLimitTouched |
    supervisor::StatusWord::kFollowingError | supervisor::StatusWord::kSetpointAck |
    protocol::kStatusLinkMode | protocol::kStatusLinkLost;

// fault_bit() of every fault code 1..kMaxFaultCode.
constexpr std::uint32_t kCauseDefined =
    ((std::uint32_t{1} << (supervisor::kMaxFaultCode + 1)) - 1u) & ~std::uint32_t{1};

}  // namespace

bool check_trace_info(const protocol::TraceInfo& i, std::string& why) {
  if (i.capacity == 0 || i.capacity > 32768)
    return (why = line("target reports a trace capacity of %.0f records (accepted 1..32768)", i.capacity)), false;
  if (i.size > i.capacity || i.post_ticks >= i.capacity || i.post_left > i.post_ticks)
    return (why = line("target reports %.0f trace records held, %.0f post-trigger ticks (%.0f to come)",
                       i.size, i.post_ticks, i.post_left) +
                  " in a ring of " + std::to_string(i.capacity)),
           false;
  const bool frozen = i.phase == trace::Phase::kFrozen;
  if (frozen && (i.cause == trace::TriggerCause::kNone || i.size < i.post_ticks + 1u ||
                 i.trigger_index != i.size - 1u - i.post_ticks || i.post_left != 0))
    return (why = line("target reports a frozen capture of %.0f records with the trigger at %.0f and %.0f post-trigger ticks",
                       i.size, i.trigger_index, i.post_ticks)),
           false;
  if (!frozen && i.trigger_index != i.size)
    return (why = line("target reports a trigger index %.0f in a capture that is not frozen (%.0f held)",
                       i.trigger_index, i.size)),
           false;
  if (i.phase == trace::Phase::kIdle && i.size != 0)
    return (why = line("target reports %.0f records held by an idle capture", i.size)), false;
  return true;
}

bool check_trace_record(const trace::TraceSample& s, const hal::DacScale& dac, std::string& why) {
  const protocol::CommandReply as_command{s.tick, s.valve_code, {s.estimate[0], s.estimate[1], s.estimate[2]}, 0, 0};
  if (!check_command(as_command, dac, why)) return false;
  if (!finite_within(s.position_m, TargetLimits::kMaxSpanM))
    return (why = line("target recorded a position of %g m (must be finite, |y| <= 10 m)", s.position_m)), false;
  // The supervisor's setpoint: a master's inside the stroke, or in HOLD the
  // position captured at entry, which a transducer may report beyond it.
  if (!finite_within(s.setpoint_m, TargetLimits::kMaxSpanM))
    return (why = line("target recorded a setpoint of %g m (must be finite, |r| <= 10 m)", s.setpoint_m)), false;
  const auto state = static_cast<supervisor::DeviceState>(s.status_word & supervisor::StatusWord::kStateMask);
  if (!supervisor::valid(state) || (s.status_word & ~kStatusDefined) != 0)
    return (why = hex("target recorded status word 0x%04x (unknown state or undefined bits)", s.status_word)), false;
  if (s.fault_taken > supervisor::kMaxFaultCode)
    return (why = line("target recorded unknown fault code %.0f", s.fault_taken)), false;
  if ((s.cause_mask & ~kCauseDefined) != 0)
    return (why = hex("target recorded fault cause bits 0x%04x beyond the known fault codes", s.cause_mask)), false;
  if ((s.flags & ~trace::kFlagsDefined) != 0)
    return (why = hex("target recorded flags 0x%02x (defined: enable, trigger)", s.flags)), false;
  return true;
}

bool TelemetryClient::arm(std::uint16_t post_ticks, bool on_fault) {
  return s_.request_status(protocol::encode(protocol::TraceArm{post_ticks, on_fault}), "trace arm");
}

bool TelemetryClient::trigger() {
  return s_.request_status(protocol::encode_empty(protocol::telemetry::kTraceTrigger), "trace trigger");
}

bool TelemetryClient::info(protocol::TraceInfo& out) {
  if (!s_.send_frame(protocol::encode_empty(protocol::telemetry::kTraceInfo))) return false;
  protocol::Frame f{};
  if (!s_.await_frame(protocol::telemetry::kTraceInfoReply, f, s_.reply_timeout_ms())) return false;
  if (!protocol::decode(f, out)) return s_.refuse("malformed trace info reply; session refused");
  std::string why;
  if (!check_trace_info(out, why)) return s_.refuse(why + "; session refused");
  return true;
}

// A heartbeat every 10 ms while a download runs: the board's link monitor
// counts only commands and heartbeats, and a download can take seconds.
bool TelemetryClient::keepalive() {
  const long long t = now_ms();
  if (t - last_heartbeat_ms_ < 10) return true;
  last_heartbeat_ms_ = t;
  protocol::DeviceStatus st{};
  return s_.heartbeat(st);
}

bool TelemetryClient::read_chunk(std::uint16_t capture, std::uint16_t from, std::uint8_t count,
                                 TraceCapture& out, std::vector<bool>& have) {
  if (!s_.send_frame(protocol::encode(protocol::TraceRead{capture, from, count}))) return false;
  const int timeout = s_.reply_timeout_ms() < 500 ? s_.reply_timeout_ms() : 500;
  for (std::uint8_t k = 0; k < count; ++k) {
    protocol::Frame f{};
    if (!s_.await_frame(protocol::telemetry::kTraceRecord, f, timeout)) {
      if (s_.timed_out()) return true;  // lost: asked again
      return false;
    }
    protocol::TraceRecord r{};
    if (!protocol::decode(f, r)) return s_.refuse("malformed trace record; session refused");
    ++out.frames;
    if (r.capture != capture || r.index >= out.records.size())
      return s_.refuse(line("target sent trace record %.0f of capture %.0f while capture %.0f holds ",
                            r.index, r.capture, capture) +
                       std::to_string(out.records.size()) + " records; session refused");
    std::string why;
    if (!check_trace_record(r.sample, hello_.dac, why))
      return s_.refuse(why + " (record " + std::to_string(r.index) + "); session refused");
    if (have[r.index]) {
      if (std::memcmp(&out.records[r.index], &r.sample, sizeof r.sample) != 0)
        return s_.refuse(line("target sent two different trace records %.0f; session refused", r.index));
      continue;
    }
    out.records[r.index] = r.sample;
    have[r.index] = true;
  }
  return true;
}

bool TelemetryClient::download(TraceCapture& out, int wait_ms) {
  const long long deadline = now_ms() + wait_ms;
  protocol::TraceInfo i{};
  for (;;) {
    if (!info(i)) return false;
    if (i.phase == trace::Phase::kFrozen) break;
    if (i.phase == trace::Phase::kIdle) return s_.refuse("target's trace capture is not armed (use trace-arm first)");
    if (now_ms() >= deadline)
      return s_.refuse("target's trace capture did not freeze within " + std::to_string(wait_ms) + " ms (" +
                       std::to_string(i.size) + " records held, " +
                       (i.phase == trace::Phase::kArmed ? std::string("no trigger yet")
                                                        : std::to_string(i.post_left) + " post-trigger ticks to come") +
                       ")");
    if (!keepalive()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  out = TraceCapture{};
  out.info = i;
  out.records.assign(i.size, trace::TraceSample{});
  std::vector<bool> have(i.size, false);
  std::size_t from = 0;
  while (from < i.size) {
    for (int attempt = 0;; ++attempt) {
      std::size_t lo = from;
      while (lo < i.size && lo < from + kChunk && have[lo]) ++lo;
      const std::size_t end = std::min<std::size_t>(from + kChunk, i.size);
      if (lo == end) break;
      std::size_t hi = end;
      while (have[hi - 1]) --hi;
      if (attempt > 4)
        return s_.refuse("trace record " + std::to_string(lo) + " did not arrive after 4 requests");
      if (attempt > 0) out.rerequested += static_cast<int>(hi - lo);
      if (!keepalive()) return false;
      if (!read_chunk(i.capture, static_cast<std::uint16_t>(lo), static_cast<std::uint8_t>(hi - lo), out, have))
        return false;
    }
    from = std::min<std::size_t>(from + kChunk, i.size);
  }
  // The records must be the consecutive ticks the info names, the trigger
  // flag exactly on the trigger tick, and a fault trigger on a fault.
  for (std::size_t k = 0; k < out.records.size(); ++k) {
    const trace::TraceSample& r = out.records[k];
    if (r.tick != i.first_tick + k)
      return s_.refuse(line("target's trace record %.0f is tick %.0f, expected %.0f (consecutive from the first); session refused",
                            static_cast<double>(k), r.tick, static_cast<double>(i.first_tick + k)));
    if (((r.flags & trace::kFlagTrigger) != 0) != (k == i.trigger_index))
      return s_.refuse(line("target's trace record %.0f carries the trigger flag wrongly (the trigger is record %.0f); session refused",
                            static_cast<double>(k), i.trigger_index));
  }
  if (i.cause == trace::TriggerCause::kFault && out.records[i.trigger_index].fault_taken == 0)
    return s_.refuse("target reports a fault trigger on a tick that took no fault; session refused");
  return true;
}

namespace {

// The target's bin layout, `bits` sub-bucket bits (1..5; a board short of
// RAM serves fewer than the host's 5, hal::memory_sizes): bin count, a
// value's bin, a bin's lower edge.
template <unsigned kBits>
using Layout = timing::LogBins<kBits>;
template <class F>
auto with_layout(unsigned bits, F f) {
  switch (bits) {
    case 1: return f(Layout<1>{});
    case 2: return f(Layout<2>{});
    case 3: return f(Layout<3>{});
    case 4: return f(Layout<4>{});
    default: break;
  }
  return f(Layout<5>{});
}
std::size_t layout_count(unsigned bits) {
  return with_layout(bits, [](auto l) { return decltype(l)::kCount; });
}
std::size_t layout_index(unsigned bits, std::uint32_t v) {
  return with_layout(bits, [v](auto l) { return decltype(l)::index(v); });
}
std::uint32_t layout_lower(unsigned bits, std::size_t i) {
  return with_layout(bits, [i](auto l) { return decltype(l)::lower(i); });
}

}  // namespace

bool TelemetryClient::read_histogram(const protocol::TimingSummary& sum, protocol::TimingHistogram h,
                                     timing::HistogramData<>& out, int& frames) {
  // Each of the target's bins lands on the host bin of its lower edge (a
  // coarser layout's edges are edges of the 5-bit one): the same counts,
  // read to the target's own resolution.
  const unsigned bits = sum.sub_bits;
  out = timing::HistogramData<>{};
  std::uint16_t from = 0;
  bool first = true;
  std::uint64_t total = 0;
  std::size_t lowest = layout_count(bits), highest = 0;
  const std::string name = "timing histogram " + std::to_string(static_cast<int>(h));
  while (from < sum.bins) {
    if (!s_.send_frame(protocol::encode(protocol::TimingRead{sum.snapshot, h, from}))) return false;
    protocol::Frame f{};
    if (!s_.await_frame(protocol::telemetry::kTimingBins, f, s_.reply_timeout_ms())) return false;
    protocol::TimingBins b{};
    if (!protocol::decode(f, b)) return s_.refuse("malformed timing bins reply; session refused");
    ++frames;
    if (b.snapshot != sum.snapshot || b.histogram != h || b.from != from || b.next <= from || b.next > sum.bins)
      return s_.refuse(name + ": target answered bins from " + std::to_string(b.from) + " (next " +
                       std::to_string(b.next) + ", snapshot " + std::to_string(b.snapshot) + ") to a read from " +
                       std::to_string(from) + "; session refused");
    if (first) {
      out.count = b.count, out.min = b.min, out.max = b.max;
      first = false;
    } else if (b.count != out.count || b.min != out.min || b.max != out.max) {
      return s_.refuse(name + ": target changed its count/min/max within one snapshot; session refused");
    }
    std::uint16_t prev = from;
    for (std::uint8_t k = 0; k < b.n; ++k) {
      if (b.bin[k] < prev || (k > 0 && b.bin[k] == prev) || b.bin[k] >= b.next || b.value[k] == 0)
        return s_.refuse(name + ": target sent bin " + std::to_string(b.bin[k]) + " = " +
                         std::to_string(b.value[k]) + " out of order, outside " + std::to_string(from) + ".." +
                         std::to_string(b.next) + " or empty; session refused");
      prev = b.bin[k];
      out.bins[timing::LogBins<5>::index(layout_lower(bits, b.bin[k]))] += b.value[k];
      total += b.value[k];
      lowest = std::min<std::size_t>(lowest, b.bin[k]);
      highest = std::max<std::size_t>(highest, b.bin[k]);
    }
    if (b.n < protocol::kMaxTimingPairs && b.next != sum.bins)
      return s_.refuse(name + ": target stopped short at bin " + std::to_string(b.next) + "; session refused");
    from = b.next;
  }
  const bool saturated = out.count == 0xFFFFFFFFu;
  if (saturated ? total < out.count : total != out.count)
    return s_.refuse(name + ": target's bins sum to " + std::to_string(total) + " but its count is " +
                     std::to_string(out.count) + "; session refused");
  if (out.count > 0 &&
      (out.min > out.max || layout_index(bits, out.min) != lowest || layout_index(bits, out.max) != highest))
    return s_.refuse(name + ": target's min " + std::to_string(out.min) + " / max " + std::to_string(out.max) +
                     " do not fall in its lowest / highest bins; session refused");
  return true;
}

bool TelemetryClient::timing(TimingDownload& out) {
  if (!s_.send_frame(protocol::encode_empty(protocol::telemetry::kTimingSnapshot))) return false;
  protocol::Frame f{};
  if (!s_.await_frame(protocol::telemetry::kTimingSummary, f, s_.reply_timeout_ms())) return false;
  protocol::TimingSummary sum{};
  if (!protocol::decode(f, sum)) return s_.refuse("malformed timing snapshot reply; session refused");
  if (sum.sub_bits < 1 || sum.sub_bits > 5 || sum.bins != layout_count(sum.sub_bits))
    return s_.refuse(line("target's timing histograms have %.0f sub-bucket bits and %.0f bins; this host reads "
                          "1..5 bits with (33 - bits) x 2^bits bins (896 at 5)",
                          sum.sub_bits, sum.bins));
  const std::uint32_t period = hello_.timestamp_hz / hal::kTicksPerSecond;
  if (sum.reference != period)
    return s_.refuse(line("target's period reference is %.0f counts, not one tick of its %.0f Hz clock; session refused",
                          sum.reference, hello_.timestamp_hz));
  out = TimingDownload{};
  out.summary = sum;
  out.records.missed = sum.missed;
  out.records.period.reference = sum.reference;
  using H = protocol::TimingHistogram;
  return read_histogram(sum, H::kLatency, out.records.latency, out.frames) &&
         read_histogram(sum, H::kPeriodEarly, out.records.period.early, out.frames) &&
         read_histogram(sum, H::kPeriodLate, out.records.period.late, out.frames) &&
         read_histogram(sum, H::kCompute, out.records.compute, out.frames);
}

Trace capture_trace(const TraceCapture& c, const hal::DacScale& dac) {
  Trace t;
  t.supervised = true;  // the board runs its device state machine on every tick
  t.rows.reserve(c.records.size());
  for (const trace::TraceSample& s : c.records) {
    TraceRow row{};
    row.t_s = tick_time_s(s.tick);
    row.r_m = static_cast<double>(s.setpoint_m);
    row.y_m = static_cast<double>(s.position_m);
    for (int i = 0; i < 3; ++i) row.xh[i] = static_cast<double>(s.estimate[i]);
    row.x[0] = row.y_m;
    row.x[1] = row.xh[1];
    row.x[2] = row.xh[2];
    row.valve_code = s.valve_code;
    row.u_v = (s.flags & trace::kFlagEnabled) != 0 ? hal::counts_to_volts(s.valve_code, dac) : 0.0;
    row.state = static_cast<std::uint8_t>(s.status_word & supervisor::StatusWord::kStateMask);
    row.status_word = s.status_word;
    row.fault_taken = s.fault_taken;
    t.rows.push_back(row);
  }
  return t;
}

}  // namespace aquaservo::plant_sim
