#include "bmds/firmware_sim/bus_paced.hpp"

#include "bmds/firmware_sim/protocol.hpp"
#include "bmds/firmware_sim/wall_clock.hpp"

namespace bmds::fw {

bool InboxPort::receive(RxFrame& out) noexcept {
  if (count_ == 0) return false;
  out = ring_[head_];
  head_ = (head_ + 1) % kCapacity;
  --count_;
  return true;
}

bool InboxPort::push(const CanFrame& frame, std::uint64_t timestamp_us) noexcept {
  if (count_ == kCapacity) return false;
  ring_[(head_ + count_) % kCapacity] = RxFrame{frame, timestamp_us};
  ++count_;
  return true;
}

unsigned collect_feedback(SocketCanPort& bus, InboxPort& inbox, unsigned awaited, int grace_ms,
                          std::uint64_t now_us) {
  const std::uint64_t give_up_us = monotonic_us() + static_cast<std::uint64_t>(grace_ms) * 1000u;
  unsigned answered = 0;
  for (;;) {
    RxFrame rx;
    while (bus.receive(rx)) {
      int node = 0;
      if (!rx.frame.error && classify(rx.frame.id, &node) == MessageKind::kFeedback)
        answered |= 1u << (node - 1);
      inbox.push(rx.frame, now_us);
    }
    if ((answered & awaited) == awaited) return answered;
    const std::uint64_t now = monotonic_us();
    if (now >= give_up_us) return answered;
    bus.wait_readable(static_cast<int>((give_up_us - now + 999) / 1000));
  }
}

std::uint64_t SyncClock::sent_at_us(const CanFrame& frame) noexcept {
  SyncMsg sync;
  if (!frame.error && frame.id == kSyncId && decode(frame, sync) == DecodeStatus::kOk) {
    // A SYNC lost on the way still advances the count: the sequence number says by how much.
    syncs_ += have_sync_ ? static_cast<std::uint8_t>(sync.seq - last_seq_) : sync.seq;
    have_sync_ = true;
    last_seq_ = sync.seq;
    return (syncs_ - 1) * period_us_;
  }
  const std::uint64_t last_sync_us = syncs_ == 0 ? 0 : (syncs_ - 1) * period_us_;
  return last_sync_us + offset_us_;
}

}  // namespace bmds::fw
