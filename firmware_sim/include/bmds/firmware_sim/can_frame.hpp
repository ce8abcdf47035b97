// A CAN or CAN FD frame as every transport of firmware_sim sees it (mirrors struct canfd_frame
// without depending on Linux headers, so the in-process bus builds anywhere).
#pragma once

#include <cstdint>

namespace bmds::fw {

/// Largest payload of a CAN FD frame.
inline constexpr int kMaxPayloadBytes = 64;

struct CanFrame {
  std::uint32_t id = 0;  ///< 11-bit identifier (our protocol uses base frames only)
  std::uint8_t len = 0;  ///< payload length in bytes, one of the valid CAN FD lengths
  bool fd = true;        ///< CAN FD format (false: classical CAN, len <= 8)
  bool brs = true;       ///< bit rate switch: the data phase runs at the data bitrate
  bool error = false;    ///< an error frame reported by the controller (id = error class)
  std::uint8_t data[kMaxPayloadBytes] = {};
};

/// Error-frame classes (the subset of linux/can/error.h that the controller reacts to).
enum class BusErrorClass : std::uint32_t {
  kController = 0x004,  ///< CAN_ERR_CRTL: error warning / passive
  kProtocol = 0x008,    ///< CAN_ERR_PROT: form, stuff or bit error seen
  kBusOff = 0x040,      ///< CAN_ERR_BUSOFF: the node left the bus
};

/// True for the lengths a CAN FD DLC can express (0..8, 12, 16, 20, 24, 32, 48, 64).
/// Real-time safe: yes.
constexpr bool is_valid_fd_length(int len) noexcept {
  return (len >= 0 && len <= 8) || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 ||
         len == 48 || len == 64;
}

}  // namespace bmds::fw
