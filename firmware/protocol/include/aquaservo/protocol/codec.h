// Little-endian field packing for frame payloads. Floats travel as their
// IEEE-754 bit pattern, so a value crosses the link without rounding.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

namespace aquaservo::protocol {

/// Appends fields to a fixed buffer; overflow sets !ok() instead of writing.
class Writer {
 public:
  /// Writes into buf[0..cap).
  constexpr Writer(std::uint8_t* buf, std::size_t cap) : buf_(buf), cap_(cap) {}
  /// Appends one field (u8, u16, u32, i32 two's complement, f32 IEEE bits), little-endian.
  constexpr void u8(std::uint8_t v) { put(v); }
  constexpr void u16(std::uint16_t v) {
    put(static_cast<std::uint8_t>(v & 0xFFu));
    put(static_cast<std::uint8_t>(v >> 8));
  }
  constexpr void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) put(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  constexpr void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  constexpr void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  /// Bytes written so far.
  constexpr std::size_t size() const { return n_; }
  /// False once a field did not fit.
  constexpr bool ok() const { return ok_; }

 private:
  constexpr void put(std::uint8_t v) {
    if (n_ < cap_) buf_[n_++] = v;
    else ok_ = false;
  }
  std::uint8_t* buf_;
  std::size_t cap_;
  std::size_t n_ = 0;
  bool ok_ = true;
};

/// Reads fields from a payload; reading past the end sets !ok() and yields 0.
class Reader {
 public:
  /// Reads from buf[0..n).
  constexpr Reader(const std::uint8_t* buf, std::size_t n) : buf_(buf), n_(n) {}
  /// Takes one field, the inverse of the Writer's.
  constexpr std::uint8_t u8() { return get(); }
  constexpr std::uint16_t u16() {
    const std::uint16_t lo = get();
    return static_cast<std::uint16_t>(lo | (get() << 8));
  }
  constexpr std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(get()) << (8 * i);
    return v;
  }
  constexpr std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  constexpr float f32() { return std::bit_cast<float>(u32()); }
  /// True when every read was in bounds and the payload is fully consumed.
  constexpr bool done() const { return ok_ && pos_ == n_; }

 private:
  constexpr std::uint8_t get() {
    if (pos_ < n_) return buf_[pos_++];
    ok_ = false;
    return 0;
  }
  const std::uint8_t* buf_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace aquaservo::protocol
