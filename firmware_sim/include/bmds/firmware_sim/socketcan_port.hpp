// Linux SocketCAN transport: a PF_CAN/SOCK_RAW/CAN_RAW socket bound by interface name (vcan0,
// can0), CAN FD frames enabled, error frames subscribed, the receive buffer raised with
// SO_RCVBUFFORCE (the default silently drops frames in bursts). The only code of the servo and
// controller programs that does socket syscalls.
#pragma once

#include <cstdint>
#include <string>

#include "bmds/firmware_sim/can_port.hpp"

namespace bmds::fw {

class SocketCanPort final : public CanPort {
 public:
  /// Opens and binds; throws std::runtime_error naming the interface and the failing call.
  /// Reception timestamps are CLOCK_MONOTONIC minus `epoch_us`, i.e. on the caller's clock.
  /// Real-time safe: no.
  explicit SocketCanPort(const std::string& iface, std::uint64_t epoch_us = 0,
                         int receive_buffer_bytes = 4 << 20);
  ~SocketCanPort();
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  /// Non-blocking write. Real-time safe: yes (one syscall).
  bool send(const CanFrame& frame, std::uint64_t now_us) noexcept override;
  /// Non-blocking read; the timestamp is CLOCK_MONOTONIC at reception minus the epoch [us].
  /// Real-time safe: yes (one syscall).
  bool receive(RxFrame& out) noexcept override;

  /// Blocks until a frame can be received or `timeout_ms` have passed; true when one can.
  /// Real-time safe: no (blocks).
  bool wait_readable(int timeout_ms) noexcept;

  /// Kernel-side acceptance filter: only identifiers with (id & mask) == (filter_id & mask)
  /// for one of the pairs are received (error frames always are); count 0: no data frames (a
  /// socket that only sends). Real-time safe: no.
  void set_filters(const std::uint32_t* ids, const std::uint32_t* masks, int count);

  int receive_buffer_bytes() const { return rcvbuf_; }
  bool receive_buffer_forced() const { return forced_; }
  std::uint64_t send_errors() const { return send_errors_; }

 private:
  int fd_ = -1;
  std::uint64_t epoch_us_ = 0;
  int rcvbuf_ = 0;
  bool forced_ = false;
  std::uint64_t send_errors_ = 0;
};

}  // namespace bmds::fw
