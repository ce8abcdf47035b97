// The one transport interface of firmware_sim: the in-process virtual bus (virtual_bus.hpp) and
// Linux SocketCAN (socketcan_port.hpp) both implement it, so servo nodes and the controller
// never know which bus they are on.
#pragma once

#include <cstdint>

#include "bmds/firmware_sim/can_frame.hpp"

namespace bmds::fw {

struct RxFrame {
  CanFrame frame;
  std::uint64_t timestamp_us = 0;  ///< reception time on the transport's clock
};

class CanPort {
 public:
  /// Queues a frame for transmission; false when the transport refused it (queue full, write
  /// error). Real-time safe: yes.
  virtual bool send(const CanFrame& frame, std::uint64_t now_us) noexcept = 0;
  /// Takes the oldest received frame; false when there is none. Real-time safe: yes.
  virtual bool receive(RxFrame& out) noexcept = 0;

 protected:
  // Ports are owned by their concrete type, never deleted through CanPort: no virtual
  // destructor, so a bare-metal build does not pull in operator delete (toolchains/ checks that
  // the firmware links no heap).
  ~CanPort() = default;
};

}  // namespace bmds::fw
