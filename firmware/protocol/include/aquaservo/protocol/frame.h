// Link frames between the host harness and a target: small, versioned,
// length-prefixed and CRC-checked.
//
//   byte 0        kSync (0xA5)
//   byte 1        kVersion
//   byte 2        message type (messages.h)
//   byte 3        payload length N, 0..kMaxPayload
//   bytes 4..N+3  payload (little-endian fields)
//   bytes N+4..5  CRC-16/CCITT-FALSE of bytes 1..N+3, low byte first
//
// Fixed-size buffers only; the parser consumes one byte at a time so a
// target can feed it straight from its UART.
#pragma once

#include <cstddef>
#include <cstdint>

#include "aquaservo/protocol/crc16.h"

namespace aquaservo::protocol {

/// First byte of every frame.
inline constexpr std::uint8_t kSync = 0xA5;
/// Protocol version; bump on any change to a message layout. Version 2
/// added the device state (link mode, control and status words, heartbeat,
/// link monitor), telemetry and trace capture (device_messages.h,
/// telemetry_messages.h).
inline constexpr std::uint8_t kVersion = 2;
/// The one older version still recognised: a version-1 host's hello gets a
/// version-1 hello reply that names kVersion, so the old host stops with
/// its own "target speaks version 2" error; a version-1 target's refusal
/// of a version-2 frame lets a new host say why. Nothing else of version 1
/// is served.
inline constexpr std::uint8_t kLegacyVersion = 1;
/// Largest payload: the biggest messages are 44 bytes (the identification
/// start, the telemetry group's timing bins; a trace record is 38).
inline constexpr std::size_t kMaxPayload = 48;
/// Sync, version, type, length.
inline constexpr std::size_t kHeaderBytes = 4;
/// CRC-16, low byte first.
inline constexpr std::size_t kCrcBytes = 2;
/// Longest frame on the wire.
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytes + kMaxPayload + kCrcBytes;

/// A decoded frame: type and payload.
struct Frame {
  std::uint8_t version = kVersion;  ///< kVersion or kLegacyVersion
  std::uint8_t type = 0;
  std::uint8_t length = 0;
  std::uint8_t payload[kMaxPayload]{};
};

/// An encoded frame ready to send.
struct Wire {
  std::uint8_t bytes[kMaxFrameBytes]{};
  std::size_t size = 0;
};

/// Encodes type + payload; length must be <= kMaxPayload (callers pass
/// message encoders' fixed sizes). version: kVersion except for the
/// legacy refusal (reframed()). Pure.
constexpr Wire encode_frame(std::uint8_t type, const std::uint8_t* payload, std::size_t length,
                            std::uint8_t version = kVersion) {
  Wire w{};
  if (length > kMaxPayload) return w;  // size 0: nothing to send
  w.bytes[0] = kSync;
  w.bytes[1] = version;
  w.bytes[2] = type;
  w.bytes[3] = static_cast<std::uint8_t>(length);
  for (std::size_t i = 0; i < length; ++i) w.bytes[kHeaderBytes + i] = payload[i];
  const std::uint16_t crc = crc16(w.bytes + 1, kHeaderBytes - 1 + length);
  w.bytes[kHeaderBytes + length] = static_cast<std::uint8_t>(crc & 0xFFu);
  w.bytes[kHeaderBytes + length + 1] = static_cast<std::uint8_t>(crc >> 8);
  w.size = kHeaderBytes + length + kCrcBytes;
  return w;
}

/// The same frame under another version byte (CRC recomputed); pure.
constexpr Wire reframed(const Wire& w, std::uint8_t version) {
  if (w.size < kHeaderBytes + kCrcBytes) return Wire{};
  return encode_frame(w.bytes[2], w.bytes + kHeaderBytes, w.bytes[3], version);
}

/// What push() made of the latest byte.
enum class ParseResult : std::uint8_t {
  kNeedMore,    ///< frame incomplete (or hunting for kSync)
  kFrame,       ///< frame() holds a complete, checked frame
  kBadCrc,      ///< a frame arrived with a wrong CRC and was dropped
  kBadVersion,  ///< a frame of an unknown protocol version was dropped
  kBadLength,   ///< declared length above kMaxPayload; dropped
};

/// Byte-at-a-time frame parser. Not interrupt-safe to share: one parser
/// per link, fed from one context.
class FrameParser {
 public:
  /// Consumes one byte. After kFrame, frame() is valid until the next push();
  /// frame().version tells a kLegacyVersion frame from a current one.
  constexpr ParseResult push(std::uint8_t b) {
    switch (state_) {
      case State::kHunt:
        if (b == kSync) {
          state_ = State::kVersion;
          crc_ = kCrcInit;
        }
        return ParseResult::kNeedMore;
      case State::kVersion:
        crc_ = crc16_update(crc_, b);
        version_ = b;
        state_ = State::kType;
        return ParseResult::kNeedMore;
      case State::kType:
        crc_ = crc16_update(crc_, b);
        frame_.type = b;
        state_ = State::kLength;
        return ParseResult::kNeedMore;
      case State::kLength:
        if (b > kMaxPayload) {
          state_ = State::kHunt;
          return ParseResult::kBadLength;
        }
        crc_ = crc16_update(crc_, b);
        frame_.length = b;
        index_ = 0;
        state_ = b == 0 ? State::kCrcLow : State::kPayload;
        return ParseResult::kNeedMore;
      case State::kPayload:
        crc_ = crc16_update(crc_, b);
        frame_.payload[index_++] = b;
        if (index_ == frame_.length) state_ = State::kCrcLow;
        return ParseResult::kNeedMore;
      case State::kCrcLow:
        crc_low_ = b;
        state_ = State::kCrcHigh;
        return ParseResult::kNeedMore;
      case State::kCrcHigh: {
        state_ = State::kHunt;
        const std::uint16_t got = static_cast<std::uint16_t>(crc_low_ | (b << 8));
        if (got != crc_) return ParseResult::kBadCrc;
        if (version_ != kVersion && version_ != kLegacyVersion) return ParseResult::kBadVersion;
        frame_.version = version_;
        return ParseResult::kFrame;
      }
    }
    state_ = State::kHunt;
    return ParseResult::kNeedMore;
  }

  /// The last complete frame.
  constexpr const Frame& frame() const { return frame_; }

 private:
  enum class State : std::uint8_t { kHunt, kVersion, kType, kLength, kPayload, kCrcLow, kCrcHigh };
  State state_ = State::kHunt;
  std::uint8_t version_ = 0;
  std::uint8_t crc_low_ = 0;
  std::uint16_t crc_ = kCrcInit;
  std::size_t index_ = 0;
  Frame frame_{};
};

}  // namespace aquaservo::protocol
