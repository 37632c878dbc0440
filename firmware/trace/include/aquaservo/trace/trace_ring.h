// Trace capture on the target: the oscilloscope of valve electronics. A
// fixed-size ring holds the last N supervised ticks; it is armed by the
// master, frozen by a trigger (a fault that entered FAULT_REACTION, or the
// master's command) after a configurable number of post-trigger ticks, and
// then read out record by record while nothing writes it any more.
//
// Pure, fixed-size, no heap, no libm. One writer (the tick, record()); the
// main context arms, triggers and reads it with the tick masked (or, when
// frozen(), freely: a frozen ring is never written).
//
// Cost of record() (tests/target/trace_cost.sh, Cortex-M4F -O3): idle or
// frozen, one load and a branch; armed, the copy of one 36-byte record plus
// the index and phase bookkeeping (docs/supervisor.md, "Trace capture").
#pragma once

#include <cstddef>
#include <cstdint>

namespace aquaservo::trace {

/// One recorded tick: what the loop read, followed and wrote, as it decided
/// it. 36 bytes. Units in the names; copied whole by the tick.
struct TraceSample {
  std::uint32_t tick = 0;          ///< supervised tick number (TickInputs::tick)
  float position_m = 0.0f;         ///< y: the converted position the loop used (last valid sample)
  float setpoint_m = 0.0f;         ///< r: the setpoint the supervisor decided for this tick (TickOutputs)
  std::int32_t valve_code = 0;     ///< DAC code written this tick
  float estimate[3] = {0, 0, 0};   ///< x-hat 1..3 after the step (m, m/s, m/s^2)
  std::uint16_t cause_mask = 0;    ///< supervisor fault_bit() of each monitor violating this tick
  std::uint16_t status_word = 0;   ///< status word after the tick (device state in bits 0..3)
  std::uint8_t fault_taken = 0;    ///< supervisor::FaultCode entering FAULT_REACTION this tick, 0 none
  std::uint8_t flags = 0;          ///< kFlagEnabled | kFlagTrigger
};

/// TraceSample::flags: the valve enable was driven on this tick.
inline constexpr std::uint8_t kFlagEnabled = 1u << 0;
/// TraceSample::flags: this is the trigger tick (set by the ring).
inline constexpr std::uint8_t kFlagTrigger = 1u << 1;
/// Every flag bit defined (a reader refuses others).
inline constexpr std::uint8_t kFlagsDefined = kFlagEnabled | kFlagTrigger;

/// Ticks the target images' capture holds: 512 = 0.512 s at 1 kHz, 36 B
/// each = 18 KiB of RAM (docs/supervisor.md, "Trace capture": the RAM of
/// both images).
inline constexpr std::size_t kTargetDepth = 512;

/// Where a capture is. Wire values (telemetry messages): never renumber.
enum class Phase : std::uint8_t {
  kIdle = 0,       ///< not armed, nothing held
  kArmed = 1,      ///< recording every tick, waiting for the trigger
  kTriggered = 2,  ///< trigger seen, recording the post-trigger ticks
  kFrozen = 3,     ///< complete: held records never change until the next arm
};

/// What froze the capture. Wire values: never renumber.
enum class TriggerCause : std::uint8_t {
  kNone = 0,     ///< no trigger yet
  kCommand = 1,  ///< the master's trigger command (taken by the next tick)
  kFault = 2,    ///< a fault entered FAULT_REACTION (armed with on_fault)
};

/// Ring of the last N ticks. N a power of two (the index is a mask).
/// Not interrupt-safe to share: one writer context (record()), the other
/// calls with that writer masked.
template <std::size_t N>
class TraceRing {
  static_assert(N >= 2 && N <= 32768 && (N & (N - 1)) == 0, "capacity: a power of two, 2..32768");

 public:
  /// Records the ring holds.
  static constexpr std::size_t kCapacity = N;

  /// Drops what was held and records from the next tick on. post_ticks:
  /// ticks recorded after the trigger tick before freezing, 0..N-1 (so the
  /// trigger tick is always held; up to N-1-post_ticks ticks before it).
  /// on_fault: a fault entering FAULT_REACTION triggers too. False (and
  /// nothing changes) when post_ticks is out of range. Writer masked.
  constexpr bool arm(std::uint32_t post_ticks, bool on_fault) {
    if (post_ticks >= N) return false;
    head_ = 0;
    held_ = 0;
    post_ = static_cast<std::uint16_t>(post_ticks);
    left_ = 0;
    on_fault_ = on_fault;
    trigger_pending_ = false;
    cause_ = TriggerCause::kNone;
    phase_ = Phase::kArmed;
    return true;
  }

  /// The master's trigger: the next recorded tick is the trigger tick.
  /// False (nothing changes) unless armed. Writer masked.
  constexpr bool trigger() {
    if (phase_ != Phase::kArmed) return false;
    trigger_pending_ = true;
    return true;
  }

  /// Back to idle (drops what was held). Writer masked.
  constexpr void disarm() {
    phase_ = Phase::kIdle;
    held_ = 0;
    trigger_pending_ = false;
    cause_ = TriggerCause::kNone;
  }

  /// Records one tick: fill(TraceSample&) writes it straight into its
  /// slot (no copy on the stack), flags without kFlagTrigger. O(1), no
  /// loop; idle or frozen it returns at once without calling fill. Writer
  /// (tick) context.
  template <class Fill>
  constexpr void record_with(Fill fill) {
    if (phase_ == Phase::kIdle || phase_ == Phase::kFrozen) return;
    TraceSample& slot = buf_[head_];
    fill(slot);
    head_ = static_cast<std::uint16_t>((head_ + 1u) & (N - 1u));
    if (held_ < N) ++held_;
    if (phase_ == Phase::kArmed) {
      const bool fault = on_fault_ && slot.fault_taken != 0;
      if (!trigger_pending_ && !fault) return;
      cause_ = trigger_pending_ ? TriggerCause::kCommand : TriggerCause::kFault;
      trigger_pending_ = false;
      slot.flags = static_cast<std::uint8_t>(slot.flags | kFlagTrigger);
      left_ = post_;
      phase_ = left_ == 0 ? Phase::kFrozen : Phase::kTriggered;
      return;
    }
    if (--left_ == 0) phase_ = Phase::kFrozen;
  }

  /// Records one tick, a copy of s (record_with). Writer (tick) context.
  constexpr void record(const TraceSample& s) {
    record_with([&s](TraceSample& slot) { slot = s; });
  }

  /// True while ticks are recorded (armed or triggered).
  constexpr bool recording() const { return phase_ == Phase::kArmed || phase_ == Phase::kTriggered; }

  /// Present phase.
  constexpr Phase phase() const { return phase_; }
  /// True once the capture is complete (nothing writes it any more).
  constexpr bool frozen() const { return phase_ == Phase::kFrozen; }
  /// What triggered (kNone before the trigger tick).
  constexpr TriggerCause cause() const { return cause_; }
  /// Records held, 0..N.
  constexpr std::size_t size() const { return held_; }
  /// Post-trigger ticks asked for at arm().
  constexpr std::size_t post_ticks() const { return post_; }
  /// Post-trigger ticks still to record (kTriggered).
  constexpr std::size_t post_left() const { return left_; }
  /// Armed to trigger on a fault too.
  constexpr bool on_fault() const { return on_fault_; }

  /// Index (oldest first) of the trigger tick among the held records, once
  /// frozen; size() before that.
  constexpr std::size_t trigger_index() const {
    return phase_ == Phase::kFrozen ? held_ - 1u - post_ : held_;
  }

  /// Record i, oldest first (i < size()). Read it only when frozen() or
  /// with the writer masked.
  constexpr const TraceSample& at(std::size_t i) const {
    return buf_[(head_ + N - held_ + i) & (N - 1u)];
  }

 private:
  TraceSample buf_[N]{};
  std::uint16_t head_ = 0;   // next slot to write
  std::uint16_t held_ = 0;   // records held, saturates at N (N <= 32768 fits)
  std::uint16_t post_ = 0;   // post-trigger ticks asked for
  std::uint16_t left_ = 0;   // post-trigger ticks still to record
  Phase phase_ = Phase::kIdle;
  TriggerCause cause_ = TriggerCause::kNone;
  bool on_fault_ = false;
  bool trigger_pending_ = false;  // set by the main context, taken by the next tick
};

}  // namespace aquaservo::trace
