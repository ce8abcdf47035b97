// CRC-8/AUTOSAR (polynomial 0x2F, init 0xFF, final xor 0xFF), the checksum of AUTOSAR's E2E
// profile 2. The CAN controller's own CRC protects the wire; this one protects the payload end
// to end (driver, buffers, gateways) and, because the frame identifier is hashed in as well, it
// also rejects a payload that arrives under the wrong identifier.
#pragma once

#include <cstddef>
#include <cstdint>

namespace bmds::fw {

/// Bitwise CRC-8/AUTOSAR update over `size` bytes. Check value: crc8("123456789") = 0xDF.
/// Real-time safe: yes.
constexpr std::uint8_t crc8_update(std::uint8_t crc, const std::uint8_t* bytes,
                                   std::size_t size) noexcept {
  for (std::size_t i = 0; i < size; ++i) {
    crc = static_cast<std::uint8_t>(crc ^ bytes[i]);
    for (int bit = 0; bit < 8; ++bit) {
      const bool top = (crc & 0x80u) != 0;
      crc = static_cast<std::uint8_t>(crc << 1);
      if (top) crc = static_cast<std::uint8_t>(crc ^ 0x2Fu);
    }
  }
  return crc;
}

/// CRC-8/AUTOSAR of a plain byte string. Real-time safe: yes.
constexpr std::uint8_t crc8(const std::uint8_t* bytes, std::size_t size) noexcept {
  return static_cast<std::uint8_t>(crc8_update(0xFF, bytes, size) ^ 0xFFu);
}

/// The payload checksum of our protocol: CRC-8/AUTOSAR over the 11-bit identifier (two bytes,
/// little-endian) followed by the payload without its last byte. Real-time safe: yes.
constexpr std::uint8_t payload_crc(std::uint32_t id, const std::uint8_t* payload,
                                   std::size_t size_without_crc) noexcept {
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(id & 0xFFu),
                                    static_cast<std::uint8_t>((id >> 8) & 0x07u)};
  std::uint8_t crc = crc8_update(0xFF, id_bytes, 2);
  crc = crc8_update(crc, payload, size_without_crc);
  return static_cast<std::uint8_t>(crc ^ 0xFFu);
}

}  // namespace bmds::fw
