// Protocol version 2, telemetry group (0x50..0x5F, replies | 0x80): the
// trace capture on the target (firmware/trace/.../trace_ring.h) and the
// download of the loop's timing records (firmware/timing). Codecs in
// telemetry_codec.h. Every reply carries the capture or snapshot number it
// belongs to and every data frame its index, so the host detects a lost,
// garbled (CRC) or stale frame and asks for it again; nothing here changes
// the device state, the setpoint, the configuration or the valve outputs.
#pragma once

#include <cstdint>

#include "aquaservo/protocol/messages.h"
#include "aquaservo/trace/trace_ring.h"

namespace aquaservo::protocol {

/// Message types of the telemetry group.
namespace telemetry {
inline constexpr Type kTraceArm{0x50};      ///< arm the capture; reply kStatus
inline constexpr Type kTraceTrigger{0x51};  ///< the master's trigger; reply kStatus
inline constexpr Type kTraceInfo{0x52};     ///< where the capture is; reply kTraceInfoReply
inline constexpr Type kTraceRead{0x53};     ///< records of a frozen capture; `count` kTraceRecord replies
inline constexpr Type kTimingSnapshot{0x58};  ///< copy the timing records; reply kTimingSummary
inline constexpr Type kTimingRead{0x59};    ///< non-zero bins of one histogram; reply kTimingBins
inline constexpr Type kTraceInfoReply{0xD2};
inline constexpr Type kTraceRecord{0xD3};
inline constexpr Type kTimingSummary{0xD8};
inline constexpr Type kTimingBins{0xD9};

/// True for a request of this group.
constexpr bool is_request(std::uint8_t t) {
  return t == 0x50 || t == 0x51 || t == 0x52 || t == 0x53 || t == 0x58 || t == 0x59;
}
}  // namespace telemetry

/// Most records one kTraceRead asks for (the replies follow back to back).
inline constexpr std::uint8_t kMaxTraceReadCount = 16;
/// Most (bin, count) pairs in one kTimingBins reply.
inline constexpr std::uint8_t kMaxTimingPairs = 4;
/// Histograms of a timing snapshot, in kTimingRead's order.
enum class TimingHistogram : std::uint8_t {
  kLatency = 0,      ///< start minus planned start
  kPeriodEarly = 1,  ///< reference minus period, for periods shorter than the reference
  kPeriodLate = 2,   ///< period minus reference, otherwise
  kCompute = 3,      ///< end of write minus start of read
  kCount = 4,
};

/// kStatus details of kBadValue for telemetry requests.
enum class TelemetryRefusal : std::uint8_t {
  kPostTicks = 1,  ///< arm: post-trigger ticks >= the ring's capacity
  kCapture = 2,    ///< read: not the capture (or snapshot) held now
  kRange = 3,      ///< read: index/count beyond what is held, or count 0 / > kMaxTraceReadCount
  kHistogram = 4,  ///< timing read: histogram or bin out of range
};

/// kTraceArm payload.
struct TraceArm {
  std::uint16_t post_ticks;  ///< ticks after the trigger tick, 0..capacity-1
  bool on_fault;             ///< a fault entering FAULT_REACTION triggers too
};

/// kTraceInfoReply: where the capture is.
struct TraceInfo {
  std::uint16_t capture;     ///< number of the capture, +1 per accepted arm
  trace::Phase phase;
  trace::TriggerCause cause;
  bool on_fault;
  std::uint16_t capacity;    ///< records the ring holds (N)
  std::uint16_t size;        ///< records held now
  std::uint16_t trigger_index;  ///< index of the trigger tick once frozen, else size
  std::uint16_t post_ticks;  ///< as armed
  std::uint16_t post_left;   ///< post-trigger ticks still to come (kTriggered)
  std::uint32_t first_tick;  ///< tick of record 0 (0 when size is 0)
};

/// kTraceRead payload: records index .. index+count-1 of capture.
struct TraceRead {
  std::uint16_t capture;
  std::uint16_t index;
  std::uint8_t count;  ///< 1..kMaxTraceReadCount
};

/// kTraceRecord: one record of a frozen capture.
struct TraceRecord {
  std::uint16_t capture;
  std::uint16_t index;  ///< oldest first
  trace::TraceSample sample;
};

/// kTimingSummary: a consistent copy of the records was taken.
struct TimingSummary {
  std::uint16_t snapshot;   ///< number of the copy, +1 per kTimingSnapshot
  std::uint32_t reference;  ///< the period histograms' reference (nominal period), timestamp units
  std::uint32_t missed;     ///< missed deadlines
  std::uint8_t sub_bits;    ///< the histograms' log-linear sub-bucket bits (timing::LogBins)
  std::uint16_t bins;       ///< bins per histogram
};

/// kTimingRead payload: the non-zero bins of histogram from bin `from` on.
struct TimingRead {
  std::uint16_t snapshot;
  TimingHistogram histogram;
  std::uint16_t from;
};

/// kTimingBins: up to kMaxTimingPairs non-zero bins of one histogram.
struct TimingBins {
  std::uint16_t snapshot;
  TimingHistogram histogram;
  std::uint32_t count;  ///< the histogram's samples (saturating)
  std::uint32_t min;    ///< valid when count > 0
  std::uint32_t max;
  std::uint16_t from;   ///< as asked
  std::uint16_t next;   ///< where the next read starts; == bins when done
  std::uint8_t n;       ///< pairs used, 0..kMaxTimingPairs
  std::uint16_t bin[kMaxTimingPairs];
  std::uint32_t value[kMaxTimingPairs];
};

}  // namespace aquaservo::protocol
