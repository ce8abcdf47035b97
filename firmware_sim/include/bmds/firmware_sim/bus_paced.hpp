// Bus-paced virtual time for the programs that run on a real CAN interface (the qemu/vcan
// test). The controller's clock advances by one period per SYNC once every node that answered
// the previous SYNC has answered this one (or a wall-clock grace has passed: a node that died);
// the servos' clock is the SYNC count they have seen. Protocol, faults and detection then run on
// virtual time exactly as over the in-process virtual bus, and what the test proves (frames
// through a real kernel's CAN stack, faults detected with the right reason) does not depend on
// how fast an emulated guest happens to run. How late a wall-clock loop wakes up is what the
// jitter benchmark measures (bench/), not a test.
#pragma once

#include <cstdint>

#include "bmds/firmware_sim/can_port.hpp"
#include "bmds/firmware_sim/socketcan_port.hpp"

namespace bmds::fw {

/// A port whose received frames are pushed in by its owner (a program that reads the real bus
/// itself) and whose sent frames go out through `out`. Real-time safe: yes, all of it.
class InboxPort final : public CanPort {
 public:
  explicit InboxPort(CanPort& out) : out_(out) {}
  bool send(const CanFrame& frame, std::uint64_t now_us) noexcept override {
    return out_.send(frame, now_us);
  }
  bool receive(RxFrame& out) noexcept override;
  /// Queues a received frame; false (and the frame dropped) when the inbox is full.
  bool push(const CanFrame& frame, std::uint64_t timestamp_us) noexcept;

 private:
  static constexpr int kCapacity = 512;
  CanPort& out_;
  RxFrame ring_[kCapacity] = {};
  int head_ = 0, count_ = 0;
};

/// Bit (node - 1) for every node 1..count.
inline unsigned all_nodes(int count) noexcept {
  return (1u << count) - 1u;
}

/// The controller's side: reads `bus` into `inbox` (stamped `now_us`) until every node in
/// `awaited` has sent a FEEDBACK frame, or `grace_ms` of wall-clock time have passed without
/// that. Returns the nodes that sent one (any FEEDBACK counts; the controller judges it).
/// Real-time safe: no (blocks).
unsigned collect_feedback(SocketCanPort& bus, InboxPort& inbox, unsigned awaited, int grace_ms,
                          std::uint64_t now_us);

/// The servos' side: the virtual time at which the controller sent a frame. SYNC number n (its
/// 8-bit sequence number unwrapped) was sent at (n - 1) x period; every other frame between two
/// SYNCs at the latest SYNC + `compute_offset_us` (CONTROL and COMMAND leave in the compute
/// phase). Real-time safe: yes.
class SyncClock {
 public:
  SyncClock(std::uint32_t period_us, std::uint32_t compute_offset_us)
      : period_us_(period_us), offset_us_(compute_offset_us) {}
  std::uint64_t sent_at_us(const CanFrame& frame) noexcept;
  std::uint64_t syncs() const { return syncs_; }

 private:
  std::uint32_t period_us_, offset_us_;
  std::uint64_t syncs_ = 0;  ///< unwrapped number of the latest SYNC
  std::uint8_t last_seq_ = 0;
  bool have_sync_ = false;
};

}  // namespace bmds::fw
