// Two-copy storage of the active parameter set in flash, safe against a
// power loss after any word.
//
// Two slots (one flash sector each) hold one record (record.h) each. A
// store writes the slot that does NOT hold the newest valid record: erase
// it, program every word but the magic, then the magic (the commit). Until
// that last word lands the other slot still holds a complete valid record,
// so a cut at any point leaves the old set or the new one, never a mix: a
// record is only accepted with its magic, layout, CRC-32 and a set that
// validates. At boot the newest valid record wins; with none, the
// compiled-in defaults and a status saying so.
//
// Pure logic over a flash driver (FlashDriver below): erase a slot's
// sector, program one word, read one word. The drivers are in hal/ (STM32F4
// flash controller, QEMU emulated region) and tests/ (a power-cut simulator).
#pragma once

#include <concepts>
#include <cstdint>

#include "aquaservo/params/record.h"

namespace aquaservo::params {

/// What the storage needs from the flash: two slots of at least
/// kRecordWords words. Not interrupt-safe; called in DISABLED only.
template <class D>
concept FlashDriver = requires(D d, const D cd, std::uint32_t slot, std::uint32_t index,
                               std::uint32_t word) {
  /// Erases the sector of slot 0 or 1 to all ones; false on a flash error.
  { d.erase_slot(slot) } -> std::same_as<bool>;
  /// Programs one word (bits only go 1 -> 0); false on a flash error.
  { d.program_word(slot, index, word) } -> std::same_as<bool>;
  /// Reads one word.
  { cd.read_word(slot, index) } -> std::same_as<std::uint32_t>;
};

/// Where the set in use came from.
enum class Source : std::uint8_t {
  kDefaults = 0,  ///< no valid record: the compiled-in defaults (status flag for the user)
  kSlot0 = 1,     ///< the newest valid record is in slot 0
  kSlot1 = 2,     ///< the newest valid record is in slot 1
};

/// The outcome of load().
struct Loaded {
  ParamSet set = kDefaults;          ///< the set to use
  Source source = Source::kDefaults; ///< where it came from
  std::uint32_t seq = 0;             ///< its sequence number (0 for the defaults)
};

/// Reads slot's record. Pure apart from the reads.
template <FlashDriver D>
constexpr Decoded read_slot(const D& flash, std::uint32_t slot) {
  Record r{};
  for (std::uint32_t i = 0; i < kRecordWords; ++i) r.w[i] = flash.read_word(slot, i);
  return decode_record(r);
}

/// The newest valid record, else the defaults. Boot path.
template <FlashDriver D>
constexpr Loaded load(const D& flash) {
  const Decoded a = read_slot(flash, 0);
  const Decoded b = read_slot(flash, 1);
  Loaded out{};
  if (a.valid && (!b.valid || !newer(b.seq, a.seq))) out = {a.set, Source::kSlot0, a.seq};
  else if (b.valid) out = {b.set, Source::kSlot1, b.seq};
  return out;
}

/// Outcome of store(); values are stable (link status detail).
enum class StoreResult : std::uint8_t {
  kOk = 0,
  kInvalidSet = 1,     ///< validate() refused the set; nothing was written
  kEraseFailed = 2,    ///< the driver reported an erase error
  kProgramFailed = 3,  ///< the driver reported a programming error
  kVerifyFailed = 4,   ///< the read-back record differs from the one written
};

/// Writes p as the newest record into the slot not holding the newest
/// valid one; the other slot is never touched. Not interrupt-safe; the
/// erase takes the flash for up to seconds on a real part (DISABLED only).
template <FlashDriver D>
constexpr StoreResult store(D& flash, const ParamSet& p) {
  if (!validate(p).ok()) return StoreResult::kInvalidSet;
  const Loaded now = load(flash);
  const std::uint32_t slot = now.source == Source::kSlot0 ? 1u : 0u;
  const std::uint32_t seq = now.source == Source::kDefaults ? 1u : now.seq + 1u;
  const Record r = encode_record(p, seq);
  if (!flash.erase_slot(slot)) return StoreResult::kEraseFailed;
  for (std::uint32_t i = 1; i < kRecordWords; ++i)
    if (!flash.program_word(slot, i, r.w[i])) return StoreResult::kProgramFailed;
  if (!flash.program_word(slot, 0, r.w[0])) return StoreResult::kProgramFailed;  // commit
  for (std::uint32_t i = 0; i < kRecordWords; ++i)
    if (flash.read_word(slot, i) != r.w[i]) return StoreResult::kVerifyFailed;
  return StoreResult::kOk;
}

/// One line for each result.
constexpr const char* describe(StoreResult s) {
  switch (s) {
    case StoreResult::kOk: return "stored";
    case StoreResult::kInvalidSet: return "the set does not validate; nothing written";
    case StoreResult::kEraseFailed: return "flash erase failed";
    case StoreResult::kProgramFailed: return "flash programming failed";
    case StoreResult::kVerifyFailed: return "flash read-back differs from the record written";
  }
  return "unknown storage error";
}

}  // namespace aquaservo::params
