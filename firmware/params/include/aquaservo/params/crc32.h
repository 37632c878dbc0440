// CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, init and final
// xor 0xFFFFFFFF) over 32-bit words taken little-endian byte by byte, so
// the value equals the common CRC-32 of the record's bytes. Pure,
// constexpr, table-free (the record is a few hundred bytes, written rarely).
#pragma once

#include <cstddef>
#include <cstdint>

namespace aquaservo::params {

/// Feeds one byte into a running (pre-inverted) CRC-32 register.
constexpr std::uint32_t crc32_byte(std::uint32_t crc, std::uint8_t b) {
  crc ^= b;
  for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  return crc;
}

/// CRC-32 of n words, each as its four bytes, least significant first.
constexpr std::uint32_t crc32_words(const std::uint32_t* w, std::size_t n) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i)
    for (int byte = 0; byte < 4; ++byte)
      crc = crc32_byte(crc, static_cast<std::uint8_t>(w[i] >> (8 * byte)));
  return crc ^ 0xFFFFFFFFu;
}

// The standard check value: CRC-32 of "1234" "5678" as two words is
// 0x9AE0DAAF (the CRC-32 of the ASCII bytes "12345678").
inline constexpr std::uint32_t kCrc32CheckWords[2] = {0x34333231u, 0x38373635u};
static_assert(crc32_words(kCrc32CheckWords, 2) == 0x9AE0DAAFu);

}  // namespace aquaservo::params
