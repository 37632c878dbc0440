// The flash record of a parameter set: fixed-size 32-bit words,
//
//   word 0            kMagic  (programmed LAST: the commit word)
//   word 1            sequence number (newer = larger, serial-number order)
//   word 2            layout: kRecordVersion << 16 | kFieldCount
//   word 3            kLayoutHash: FNV-1a of every key and kind, in order
//   words 4..4+2F-1   the fields in table order, each as the two words of
//                     its IEEE-754 double (low word first)
//   last word         CRC-32 of words 1 .. last-1
//
// A record is valid when the magic, layout and CRC match and validate()
// accepts the set, so a record written by firmware with another field
// table is never read as this one's. Pure, constexpr, no heap.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

#include "aquaservo/params/crc32.h"
#include "aquaservo/params/field_table.h"
#include "aquaservo/params/validate.h"

namespace aquaservo::params {

/// "AQPS" little-endian; never equal to erased flash (0xFFFFFFFF).
inline constexpr std::uint32_t kMagic = 0x53505141u;
/// Bumped when the record layout itself (not the field table) changes.
inline constexpr std::uint32_t kRecordVersion = 1;
/// Words in one record.
inline constexpr std::size_t kRecordWords = 4 + 2 * kFieldCount + 1;

/// FNV-1a 32 over every key, its kind and its choice count: a different
/// field table gives a different hash, so its records are not misread.
constexpr std::uint32_t layout_hash() {
  std::uint32_t h = 2166136261u;
  const auto mix = [&h](std::uint8_t b) { h = (h ^ b) * 16777619u; };
  for (const Field& f : kFields) {
    for (const char* c = f.key; *c != '\0'; ++c) mix(static_cast<std::uint8_t>(*c));
    mix(static_cast<std::uint8_t>(f.kind));
    mix(f.choices.count);
  }
  return h;
}
inline constexpr std::uint32_t kLayoutHash = layout_hash();

/// One record's words.
struct Record {
  std::uint32_t w[kRecordWords]{};
};

/// Encodes p with sequence number seq. Pure.
constexpr Record encode_record(const ParamSet& p, std::uint32_t seq) {
  Record r{};
  r.w[0] = kMagic;
  r.w[1] = seq;
  r.w[2] = kRecordVersion << 16 | static_cast<std::uint32_t>(kFieldCount);
  r.w[3] = kLayoutHash;
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(get(p, kFields[i]));
    r.w[4 + 2 * i] = static_cast<std::uint32_t>(bits);
    r.w[5 + 2 * i] = static_cast<std::uint32_t>(bits >> 32);
  }
  r.w[kRecordWords - 1] = crc32_words(r.w + 1, kRecordWords - 2);
  return r;
}

/// A decoded record.
struct Decoded {
  bool valid = false;      ///< magic, layout, CRC and validate() all passed
  std::uint32_t seq = 0;   ///< sequence number when valid
  ParamSet set{};          ///< the set when valid
};

/// Decodes and checks a record. Pure.
constexpr Decoded decode_record(const Record& r) {
  Decoded d{};
  if (r.w[0] != kMagic) return d;
  if (r.w[2] != (kRecordVersion << 16 | static_cast<std::uint32_t>(kFieldCount))) return d;
  if (r.w[3] != kLayoutHash) return d;
  if (r.w[kRecordWords - 1] != crc32_words(r.w + 1, kRecordWords - 2)) return d;
  ParamSet p = kDefaults;
  for (std::size_t i = 0; i < kFieldCount; ++i) {
    const std::uint64_t bits = static_cast<std::uint64_t>(r.w[4 + 2 * i]) |
                               static_cast<std::uint64_t>(r.w[5 + 2 * i]) << 32;
    const double v = std::bit_cast<double>(bits);
    if (check_value(kFields[i], v) != ParamCode::kOk) return d;
    set(p, kFields[i], v);
  }
  if (!validate(p).ok()) return d;
  d.valid = true;
  d.seq = r.w[1];
  d.set = p;
  return d;
}

/// True when sequence a is newer than b (serial-number arithmetic, so the
/// order survives the 2^32 wrap, far beyond any flash's endurance anyway).
constexpr bool newer(std::uint32_t a, std::uint32_t b) {
  return static_cast<std::int32_t>(a - b) > 0;
}

}  // namespace aquaservo::params
