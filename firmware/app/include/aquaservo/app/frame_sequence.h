// The target's side of the frame sequence (protocol/frame_sequence.h):
// which commanding frames are fresh, and the count of those refused.
// Main context only (the link handler); no heap.
#pragma once

#include <cstdint>

#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/frame_sequence.h"

namespace aquaservo::app {

/// What the sequence check made of a frame.
enum class SequenceVerdict : std::uint8_t {
  kFresh,      ///< not a commanding frame, or newer than the last executed: handle it
  kStale,      ///< duplicate, older or out of order: refuse with kStaleFrame
  kMissing,    ///< a commanding frame of a wrong length (unnumbered): refuse as kBadFrame
};

/// The last executed sequence number and the refusals.
class FrameSequence {
 public:
  /// Checks f; a fresh commanding frame has its number taken off (f is then
  /// the message its decoder expects) and becomes the last executed. A
  /// stale or short frame changes nothing here but the refusal count.
  constexpr SequenceVerdict check(protocol::Frame& f) {
    if (!protocol::sequenced(f.type)) return SequenceVerdict::kFresh;
    std::uint32_t seq = 0;
    if (!protocol::take_sequence(f, seq)) {
      ++refused_;
      return SequenceVerdict::kMissing;
    }
    if (any_ && !protocol::newer(seq, last_)) {
      ++refused_;
      return SequenceVerdict::kStale;
    }
    last_ = seq;
    any_ = true;
    return SequenceVerdict::kFresh;
  }

  /// The last executed sequence number (0 before any): the hello reply's.
  constexpr std::uint32_t last() const { return last_; }
  /// Commanding frames refused as stale or without a number since boot.
  constexpr std::uint32_t refused() const { return refused_; }

 private:
  std::uint32_t last_ = 0;
  std::uint32_t refused_ = 0;
  bool any_ = false;  // a number was executed since boot: the first is taken as it comes
};

}  // namespace aquaservo::app
