// Codecs of the telemetry messages (telemetry_messages.h): pure,
// constexpr, one overload per message. Decoders check the layout, the
// flag bytes and the enum ranges; values are validated by whoever uses
// them (the board's TelemetryService, the host's telemetry client).
#pragma once

#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/protocol/telemetry_messages.h"

namespace aquaservo::protocol {

/// Frames a TraceArm; pure.
constexpr Wire encode(const TraceArm& a) {
  return pack(telemetry::kTraceArm, [&](Writer& w) {
    w.u16(a.post_ticks);
    w.u8(a.on_fault ? 1 : 0);
  });
}

/// Decodes a TraceArm; false for another type, a wrong length or a flag other than 0/1.
constexpr bool decode(const Frame& f, TraceArm& out) {
  if (f.type != static_cast<std::uint8_t>(telemetry::kTraceArm)) return false;
  Reader r(f.payload, f.length);
  out.post_ticks = r.u16();
  const std::uint8_t on = r.u8();
  out.on_fault = on != 0;
  return r.done() && on <= 1;
}

/// Frames a TraceInfo reply; pure.
constexpr Wire encode(const TraceInfo& i) {
  return pack(telemetry::kTraceInfoReply, [&](Writer& w) {
    w.u16(i.capture);
    w.u8(static_cast<std::uint8_t>(i.phase));
    w.u8(static_cast<std::uint8_t>(i.cause));
    w.u8(i.on_fault ? 1 : 0);
    w.u16(i.capacity);
    w.u16(i.size);
    w.u16(i.trigger_index);
    w.u16(i.post_ticks);
    w.u16(i.post_left);
    w.u32(i.first_tick);
  });
}

/// Decodes a TraceInfo reply; false for another type, a wrong length, an
/// unknown phase or cause, or a flag other than 0/1.
constexpr bool decode(const Frame& f, TraceInfo& out) {
  if (f.type != static_cast<std::uint8_t>(telemetry::kTraceInfoReply)) return false;
  Reader r(f.payload, f.length);
  out.capture = r.u16();
  const std::uint8_t phase = r.u8();
  const std::uint8_t cause = r.u8();
  const std::uint8_t on = r.u8();
  out.phase = static_cast<trace::Phase>(phase);
  out.cause = static_cast<trace::TriggerCause>(cause);
  out.on_fault = on != 0;
  out.capacity = r.u16();
  out.size = r.u16();
  out.trigger_index = r.u16();
  out.post_ticks = r.u16();
  out.post_left = r.u16();
  out.first_tick = r.u32();
  return r.done() && phase <= static_cast<std::uint8_t>(trace::Phase::kFrozen) &&
         cause <= static_cast<std::uint8_t>(trace::TriggerCause::kFault) && on <= 1;
}

/// Frames a TraceRead; pure.
constexpr Wire encode(const TraceRead& q) {
  return pack(telemetry::kTraceRead, [&](Writer& w) {
    w.u16(q.capture);
    w.u16(q.index);
    w.u8(q.count);
  });
}

/// Decodes a TraceRead; false for another type or a wrong length.
constexpr bool decode(const Frame& f, TraceRead& out) {
  if (f.type != static_cast<std::uint8_t>(telemetry::kTraceRead)) return false;
  Reader r(f.payload, f.length);
  out.capture = r.u16();
  out.index = r.u16();
  out.count = r.u8();
  return r.done();
}

/// Frames one TraceRecord (38 bytes of payload); pure.
constexpr Wire encode(const TraceRecord& t) {
  return pack(telemetry::kTraceRecord, [&](Writer& w) {
    const trace::TraceSample& s = t.sample;
    w.u16(t.capture);
    w.u16(t.index);
    w.u32(s.tick);
    w.f32(s.position_m);
    w.f32(s.setpoint_m);
    w.i32(s.valve_code);
    for (float e : s.estimate) w.f32(e);
    w.u16(s.cause_mask);
    w.u16(s.status_word);
    w.u8(s.fault_taken);
    w.u8(s.flags);
  });
}

/// Decodes a TraceRecord; false for another type or a wrong length (the
/// host checks the values).
constexpr bool decode(const Frame& f, TraceRecord& out) {
  if (f.type != static_cast<std::uint8_t>(telemetry::kTraceRecord)) return false;
  Reader r(f.payload, f.length);
  trace::TraceSample& s = out.sample;
  out.capture = r.u16();
  out.index = r.u16();
  s.tick = r.u32();
  s.position_m = r.f32();
  s.setpoint_m = r.f32();
  s.valve_code = r.i32();
  for (float& e : s.estimate) e = r.f32();
  s.cause_mask = r.u16();
  s.status_word = r.u16();
  s.fault_taken = r.u8();
  s.flags = r.u8();
  return r.done();
}

/// Frames a TimingSummary; pure.
constexpr Wire encode(const TimingSummary& s) {
  return pack(telemetry::kTimingSummary, [&](Writer& w) {
    w.u16(s.snapshot);
    w.u32(s.reference);
    w.u32(s.missed);
    w.u8(s.sub_bits);
    w.u16(s.bins);
  });
}

/// Decodes a TimingSummary; false for another type or a wrong length.
constexpr bool decode(const Frame& f, TimingSummary& out) {
  if (f.type != static_cast<std::uint8_t>(telemetry::kTimingSummary)) return false;
  Reader r(f.payload, f.length);
  out.snapshot = r.u16();
  out.reference = r.u32();
  out.missed = r.u32();
  out.sub_bits = r.u8();
  out.bins = r.u16();
  return r.done();
}

/// Frames a TimingRead; pure.
constexpr Wire encode(const TimingRead& q) {
  return pack(telemetry::kTimingRead, [&](Writer& w) {
    w.u16(q.snapshot);
    w.u8(static_cast<std::uint8_t>(q.histogram));
    w.u16(q.from);
  });
}

/// Decodes a TimingRead; false for another type, a wrong length or an unknown histogram.
constexpr bool decode(const Frame& f, TimingRead& out) {
  if (f.type != static_cast<std::uint8_t>(telemetry::kTimingRead)) return false;
  Reader r(f.payload, f.length);
  out.snapshot = r.u16();
  const std::uint8_t h = r.u8();
  out.histogram = static_cast<TimingHistogram>(h);
  out.from = r.u16();
  return r.done() && h < static_cast<std::uint8_t>(TimingHistogram::kCount);
}

/// Frames TimingBins (20 + 6 n bytes); pure.
constexpr Wire encode(const TimingBins& b) {
  return pack(telemetry::kTimingBins, [&](Writer& w) {
    w.u16(b.snapshot);
    w.u8(static_cast<std::uint8_t>(b.histogram));
    w.u32(b.count);
    w.u32(b.min);
    w.u32(b.max);
    w.u16(b.from);
    w.u16(b.next);
    const std::uint8_t n = b.n > kMaxTimingPairs ? kMaxTimingPairs : b.n;
    w.u8(n);
    for (std::uint8_t i = 0; i < n; ++i) {
      w.u16(b.bin[i]);
      w.u32(b.value[i]);
    }
  });
}

/// Decodes TimingBins; false for another type, a length that does not
/// match n, n above kMaxTimingPairs or an unknown histogram.
constexpr bool decode(const Frame& f, TimingBins& out) {
  if (f.type != static_cast<std::uint8_t>(telemetry::kTimingBins)) return false;
  Reader r(f.payload, f.length);
  out.snapshot = r.u16();
  const std::uint8_t h = r.u8();
  out.histogram = static_cast<TimingHistogram>(h);
  out.count = r.u32();
  out.min = r.u32();
  out.max = r.u32();
  out.from = r.u16();
  out.next = r.u16();
  out.n = r.u8();
  if (out.n > kMaxTimingPairs) return false;
  for (std::uint8_t i = 0; i < out.n; ++i) {
    out.bin[i] = r.u16();
    out.value[i] = r.u32();
  }
  return r.done() && h < static_cast<std::uint8_t>(TimingHistogram::kCount);
}

}  // namespace aquaservo::protocol
