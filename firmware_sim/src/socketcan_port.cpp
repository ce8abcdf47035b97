#include "bmds/firmware_sim/socketcan_port.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace bmds::fw {

namespace {

[[noreturn]] void fail(const std::string& iface, const char* what) {
  throw std::runtime_error("SocketCAN " + iface + ": " + what + ": " + std::strerror(errno));
}

std::uint64_t monotonic_us() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000u +
         static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}

}  // namespace

SocketCanPort::SocketCanPort(const std::string& iface, std::uint64_t epoch_us,
                             int receive_buffer_bytes)
    : epoch_us_(epoch_us) {
  if (iface.empty() || iface.size() >= IFNAMSIZ)
    throw std::runtime_error("SocketCAN: invalid interface name '" + iface + "'");
  fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd_ < 0) fail(iface, "socket(PF_CAN, SOCK_RAW, CAN_RAW) (is the can/can-raw module loaded?)");
  const int on = 1;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
    ::close(fd_);
    fail(iface, "setsockopt(CAN_RAW_FD_FRAMES)");
  }
  const can_err_mask_t errors = CAN_ERR_MASK;
  ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors);
  // SO_RCVBUFFORCE needs CAP_NET_ADMIN; without it fall back to SO_RCVBUF (capped by rmem_max).
  forced_ = ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &receive_buffer_bytes,
                         sizeof receive_buffer_bytes) == 0;
  if (!forced_)
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
  socklen_t len = sizeof rcvbuf_;
  ::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_, &len);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, iface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) {
    ::close(fd_);
    fail(iface, "ioctl(SIOCGIFINDEX) (does the interface exist?)");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd_);
    fail(iface, "bind");
  }
}

void SocketCanPort::set_filters(const std::uint32_t* ids, const std::uint32_t* masks, int count) {
  can_filter filters[16];
  if (count < 0 || count > 16) throw std::runtime_error("SocketCAN: 0..16 filters");
  for (int i = 0; i < count; ++i) {
    filters[i].can_id = ids[i] & CAN_SFF_MASK;
    // Match base frames only: the EFF and RTR flags must be clear.
    filters[i].can_mask = (masks[i] & CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                   static_cast<socklen_t>(sizeof(can_filter) * static_cast<unsigned>(count))) != 0)
    throw std::runtime_error(std::string("SocketCAN: setsockopt(CAN_RAW_FILTER): ") +
                             std::strerror(errno));
}

bool SocketCanPort::wait_readable(int timeout_ms) noexcept {
  pollfd p{};
  p.fd = fd_;
  p.events = POLLIN;
  return ::poll(&p, 1, timeout_ms < 0 ? 0 : timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

SocketCanPort::~SocketCanPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCanPort::send(const CanFrame& frame, std::uint64_t) noexcept {
  ssize_t written;
  if (frame.fd) {
    canfd_frame out{};
    out.can_id = frame.id & CAN_SFF_MASK;
    out.len = frame.len;
    out.flags = frame.brs ? CANFD_BRS : 0;
    std::memcpy(out.data, frame.data, frame.len);
    written = ::send(fd_, &out, CANFD_MTU, MSG_DONTWAIT);
    if (written == static_cast<ssize_t>(CANFD_MTU)) return true;
  } else {
    can_frame out{};
    out.can_id = frame.id & CAN_SFF_MASK;
    out.can_dlc = frame.len > 8 ? 8 : frame.len;
    std::memcpy(out.data, frame.data, out.can_dlc);
    written = ::send(fd_, &out, CAN_MTU, MSG_DONTWAIT);
    if (written == static_cast<ssize_t>(CAN_MTU)) return true;
  }
  ++send_errors_;
  return false;
}

bool SocketCanPort::receive(RxFrame& out) noexcept {
  canfd_frame in{};
  const ssize_t n = ::recv(fd_, &in, sizeof in, MSG_DONTWAIT);
  if (n != static_cast<ssize_t>(CANFD_MTU) && n != static_cast<ssize_t>(CAN_MTU)) return false;
  out.timestamp_us = monotonic_us() - epoch_us_;
  CanFrame& f = out.frame;
  f = CanFrame{};
  if ((in.can_id & CAN_ERR_FLAG) != 0) {
    f.error = true;
    f.fd = false;
    f.brs = false;
    const canid_t cls = in.can_id & CAN_ERR_MASK;
    f.id = (cls & CAN_ERR_BUSOFF) ? static_cast<std::uint32_t>(BusErrorClass::kBusOff)
           : (cls & CAN_ERR_PROT) ? static_cast<std::uint32_t>(BusErrorClass::kProtocol)
                                  : static_cast<std::uint32_t>(BusErrorClass::kController);
    f.len = 8;
    return true;
  }
  if ((in.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) {  // not our protocol: hand it on as
    f.id = 0x7FF;                                          // an unknown identifier
    f.len = 0;
    return true;
  }
  f.id = in.can_id & CAN_SFF_MASK;
  f.fd = n == static_cast<ssize_t>(CANFD_MTU);
  f.brs = f.fd && (in.flags & CANFD_BRS) != 0;
  f.len = in.len > (f.fd ? 64 : 8) ? static_cast<std::uint8_t>(f.fd ? 64 : 8) : in.len;
  std::memcpy(f.data, in.data, f.len);
  return true;
}

}  // namespace bmds::fw
