// CRC-16/CCITT-FALSE: polynomial 0x1021, initial value 0xFFFF, no
// reflection, no final XOR. Check value for the ASCII string "123456789"
// is 0x29B1. Bitwise (no table): 16 bytes of code beat 512 bytes of flash
// at the frame rates of a 1 kHz link.
#pragma once

#include <cstddef>
#include <cstdint>

namespace aquaservo::protocol {

/// Initial register value of CRC-16/CCITT-FALSE.
inline constexpr std::uint16_t kCrcInit = 0xFFFF;

/// Feeds one byte into the running CRC; pure, interrupt-safe.
constexpr std::uint16_t crc16_update(std::uint16_t crc, std::uint8_t byte) {
  crc = static_cast<std::uint16_t>(crc ^ (static_cast<std::uint16_t>(byte) << 8));
  for (int bit = 0; bit < 8; ++bit) {
    const bool msb = (crc & 0x8000u) != 0;
    crc = static_cast<std::uint16_t>(crc << 1);
    if (msb) crc = static_cast<std::uint16_t>(crc ^ 0x1021u);
  }
  return crc;
}

/// CRC of a whole buffer; pure, interrupt-safe.
constexpr std::uint16_t crc16(const std::uint8_t* data, std::size_t n,
                              std::uint16_t crc = kCrcInit) {
  for (std::size_t i = 0; i < n; ++i) crc = crc16_update(crc, data[i]);
  return crc;
}

}  // namespace aquaservo::protocol
