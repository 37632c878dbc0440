// Link messages for the axis parameter set (firmware/params): stage one
// field, act on the staged set (apply, store, load, revert, defaults),
// read a field back. Each request gets exactly one reply. Kept in its own
// header so the rest of the protocol is untouched; the values carried are
// validated on the target by the shared parameter code.
//
//   kParamSet     0x20  {u8 field, f64 value}        -> kParamReply
//   kParamCommand 0x21  {u8 op}                      -> kParamReply
//   kParamGet     0x22  {u8 field}                   -> kParamValue
//   kParamReply   0xA0  {u8 request, u8 outcome, u8 detail, u8 field, u8 source, u32 seq}
//   kParamValue   0xA2  {u8 field, f64 staged, f64 active, u8 source, u32 seq}
//
// f64 travels as its IEEE-754 bits, low 32-bit word first (little-endian).
// Types 0x20..0x2F (replies | 0x80) belong to this group, as 0x10..0x1F
// belong to the device messages (device_messages.h).
#pragma once

#include <bit>
#include <cstdint>

#include "aquaservo/protocol/codec.h"
#include "aquaservo/protocol/frame.h"

namespace aquaservo::protocol {

/// Message types of the parameter messages (outside messages.h's Type so
/// the two can evolve independently; 0x20..0x2F collide with no other group).
enum class ParamType : std::uint8_t {
  kSet = 0x20,
  kCommand = 0x21,
  kGet = 0x22,
  kReply = 0xA0,
  kValue = 0xA2,
};

/// What a kParamCommand asks for.
enum class ParamOp : std::uint8_t {
  kApply = 0,     ///< design the staged set on the board and configure the loop (DISABLED only)
  kStore = 1,     ///< check the staged set, write it to flash (two copies), make it active
  kLoad = 2,      ///< the boot path again: newest valid flash copy, else defaults
  kRevert = 3,    ///< staged := active
  kDefaults = 4,  ///< staged := the compiled-in defaults
};

/// Outcome of a parameter request.
enum class ParamOutcome : std::uint8_t {
  kOk = 0,
  kValueRefused = 1,   ///< detail = params::ParamCode, field = the field
  kDesignRefused = 2,  ///< detail = params::DesignCode (field = the field for kInvalidSet)
  kNotDisabled = 3,    ///< refused: apply needs DISABLED; store needs DISABLED or a link-paced board
  kStoreFailed = 4,    ///< detail = params::StoreResult
  kBadRequest = 5,     ///< unknown op or field index
};

/// Stage one field (a choice's value is its index, a sign +-1).
struct ParamSetRequest {
  std::uint8_t field;
  double value;
};

/// Act on the staged/active set.
struct ParamCommandRequest {
  ParamOp op;
};

/// Read one field back.
struct ParamGetRequest {
  std::uint8_t field;
};

/// Reply to kParamSet and kParamCommand.
struct ParamReply {
  std::uint8_t request;   ///< the request's type
  ParamOutcome outcome;
  std::uint8_t detail;    ///< code per outcome
  std::uint8_t field;     ///< the field concerned, else 0
  std::uint8_t source;    ///< params::Source of the active set
  std::uint32_t seq;      ///< flash sequence number of the active set (0: defaults)
};

/// Reply to kParamGet.
struct ParamValue {
  std::uint8_t field;
  double staged;
  double active;
  std::uint8_t source;   ///< params::Source of the active set
  std::uint32_t seq;
};

namespace detail {
constexpr void f64(Writer& w, double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  w.u32(static_cast<std::uint32_t>(bits));
  w.u32(static_cast<std::uint32_t>(bits >> 32));
}
constexpr double f64(Reader& r) {
  const std::uint64_t lo = r.u32();
  const std::uint64_t hi = r.u32();
  return std::bit_cast<double>(lo | hi << 32);
}
template <class Fill>
constexpr Wire pack_param(ParamType t, Fill fill) {
  std::uint8_t p[kMaxPayload]{};
  Writer w(p, sizeof p);
  fill(w);
  return encode_frame(static_cast<std::uint8_t>(t), p, w.size());
}
}  // namespace detail

/// Encoders; pure, interrupt-safe.
constexpr Wire encode(const ParamSetRequest& m) {
  return detail::pack_param(ParamType::kSet, [&](Writer& w) {
    w.u8(m.field);
    detail::f64(w, m.value);
  });
}
constexpr Wire encode(const ParamCommandRequest& m) {
  return detail::pack_param(ParamType::kCommand, [&](Writer& w) { w.u8(static_cast<std::uint8_t>(m.op)); });
}
constexpr Wire encode(const ParamGetRequest& m) {
  return detail::pack_param(ParamType::kGet, [&](Writer& w) { w.u8(m.field); });
}
constexpr Wire encode(const ParamReply& m) {
  return detail::pack_param(ParamType::kReply, [&](Writer& w) {
    w.u8(m.request);
    w.u8(static_cast<std::uint8_t>(m.outcome));
    w.u8(m.detail);
    w.u8(m.field);
    w.u8(m.source);
    w.u32(m.seq);
  });
}
constexpr Wire encode(const ParamValue& m) {
  return detail::pack_param(ParamType::kValue, [&](Writer& w) {
    w.u8(m.field);
    detail::f64(w, m.staged);
    detail::f64(w, m.active);
    w.u8(m.source);
    w.u32(m.seq);
  });
}

/// Decoders: false for another type or a wrong length; values unchecked.
constexpr bool decode(const Frame& f, ParamSetRequest& out) {
  if (f.type != std::uint8_t(ParamType::kSet)) return false;
  Reader r(f.payload, f.length);
  out.field = r.u8();
  out.value = detail::f64(r);
  return r.done();
}
constexpr bool decode(const Frame& f, ParamCommandRequest& out) {
  if (f.type != std::uint8_t(ParamType::kCommand)) return false;
  Reader r(f.payload, f.length);
  out.op = static_cast<ParamOp>(r.u8());
  return r.done();
}
constexpr bool decode(const Frame& f, ParamGetRequest& out) {
  if (f.type != std::uint8_t(ParamType::kGet)) return false;
  Reader r(f.payload, f.length);
  out.field = r.u8();
  return r.done();
}
constexpr bool decode(const Frame& f, ParamReply& out) {
  if (f.type != std::uint8_t(ParamType::kReply)) return false;
  Reader r(f.payload, f.length);
  out.request = r.u8();
  out.outcome = static_cast<ParamOutcome>(r.u8());
  out.detail = r.u8();
  out.field = r.u8();
  out.source = r.u8();
  out.seq = r.u32();
  return r.done();
}
constexpr bool decode(const Frame& f, ParamValue& out) {
  if (f.type != std::uint8_t(ParamType::kValue)) return false;
  Reader r(f.payload, f.length);
  out.field = r.u8();
  out.staged = detail::f64(r);
  out.active = detail::f64(r);
  out.source = r.u8();
  out.seq = r.u32();
  return r.done();
}

}  // namespace aquaservo::protocol
