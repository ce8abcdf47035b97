#include "bmds/firmware_sim/virtual_bus.hpp"

namespace bmds::fw {

VirtualPort::VirtualPort(VirtualBus* bus, int index, std::size_t capacity)
    : bus_(bus), index_(index), ring_(capacity) {}

bool VirtualPort::send(const CanFrame& frame, std::uint64_t now_us) noexcept {
  return bus_->enqueue(frame, now_us, index_);
}

bool VirtualPort::receive(RxFrame& out) noexcept {
  if (count_ == 0) return false;
  out = ring_[head_];
  head_ = (head_ + 1) % ring_.size();
  --count_;
  return true;
}

void VirtualPort::push(const CanFrame& frame, std::uint64_t timestamp_us) noexcept {
  if (count_ == ring_.size()) {
    ++bus_->stats_.rx_overflows;
    return;
  }
  RxFrame& slot = ring_[(head_ + count_) % ring_.size()];
  slot.frame = frame;
  slot.timestamp_us = timestamp_us;
  ++count_;
}

VirtualBus::VirtualBus(const Config& config) : config_(config), rng_(config.seed) {
  pending_.reserve(config.tx_capacity);
  delayed_.reserve(config.tx_capacity);
}

VirtualPort& VirtualBus::add_port() {
  ports_.push_back(std::unique_ptr<VirtualPort>(
      new VirtualPort(this, static_cast<int>(ports_.size()), config_.rx_capacity)));
  return *ports_.back();
}

void VirtualBus::add_fault(const FaultRule& rule) {
  rules_.push_back(rule);
  rule_fired_.push_back(false);
}

bool VirtualBus::enqueue(const CanFrame& frame, std::uint64_t now_us, int sender) noexcept {
  if (pending_.size() == pending_.capacity()) {
    ++stats_.tx_overflows;
    return false;
  }
  pending_.push_back(Pending{frame, now_us * 1000, order_++, sender});
  return true;
}

void VirtualBus::advance(std::uint64_t now_us) noexcept {
  const std::uint64_t now_ns = now_us * 1000;
  if (now_ns < now_ns_) return;
  now_ns_ = now_ns;
  // Bus-off rules fire once, at their start time.
  for (std::size_t r = 0; r < rules_.size(); ++r) {
    if (rules_[r].action == FaultAction::kBusOff && !rule_fired_[r] &&
        rules_[r].from_us * 1000 <= now_ns) {
      rule_fired_[r] = true;
      ++stats_.faults_applied;
      CanFrame error;
      error.error = true;
      error.fd = false;
      error.brs = false;
      error.id = static_cast<std::uint32_t>(BusErrorClass::kBusOff);
      error.len = 8;
      deliver(error, rules_[r].from_us * 1000, -1);
    }
  }
  for (;;) {
    if (busy_) {
      if (current_end_ns_ > now_ns) break;
      busy_ = false;
      bus_free_ns_ = current_end_ns_;
      release_delayed(current_end_ns_);
      finish(current_, current_end_ns_);
    }
    if (pending_.empty()) break;
    std::uint64_t earliest = pending_[0].enqueue_ns;
    for (const Pending& p : pending_) earliest = p.enqueue_ns < earliest ? p.enqueue_ns : earliest;
    const std::uint64_t start = earliest > bus_free_ns_ ? earliest : bus_free_ns_;
    if (start > now_ns) break;
    // Arbitration among the frames waiting at `start`: lowest identifier, then oldest.
    std::size_t winner = pending_.size();
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      const Pending& p = pending_[i];
      if (p.enqueue_ns > start) continue;
      if (winner == pending_.size() || p.frame.id < pending_[winner].frame.id ||
          (p.frame.id == pending_[winner].frame.id && p.order < pending_[winner].order))
        winner = i;
    }
    current_ = pending_[winner];
    pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(winner));  // no reallocation
    const FrameBits bits = current_.frame.fd ? fd_frame_bits(current_.frame.len, current_.frame.brs)
                                             : classical_frame_bits(current_.frame.len);
    const auto duration_ns = static_cast<std::uint64_t>(frame_duration_ns(bits, config_.rates));
    current_end_ns_ = start + duration_ns;
    stats_.busy_ns += duration_ns;
    ++stats_.frames;
    busy_ = true;
  }
  release_delayed(now_ns);
}

void VirtualBus::finish(const Pending& p, std::uint64_t end_ns) noexcept {
  CanFrame frame = p.frame;
  const std::uint64_t at_us = end_ns / 1000;
  int copies = 1;
  for (std::size_t r = 0; r < rules_.size(); ++r) {
    const FaultRule& rule = rules_[r];
    if (rule.action == FaultAction::kBusOff) continue;
    if ((frame.id & rule.mask) != (rule.id & rule.mask)) continue;
    if (at_us < rule.from_us || at_us >= rule.to_us) continue;
    if (rule.probability < 1.0 && rng_.uniform() >= rule.probability) continue;
    ++stats_.faults_applied;
    switch (rule.action) {
      case FaultAction::kDrop:
        return;
      case FaultAction::kCorrupt:
        if (rule.byte_index >= 0 && rule.byte_index < frame.len)
          frame.data[rule.byte_index] =
              static_cast<std::uint8_t>(frame.data[rule.byte_index] ^ rule.xor_mask);
        break;
      case FaultAction::kDuplicate:
        copies = 2;
        break;
      case FaultAction::kDelay:
        if (delayed_.size() < delayed_.capacity())
          delayed_.push_back(Delayed{frame, end_ns + rule.delay_us * 1000ull, p.sender});
        return;
      case FaultAction::kErrorFrame: {
        CanFrame error;
        error.error = true;
        error.fd = false;
        error.brs = false;
        error.id = static_cast<std::uint32_t>(BusErrorClass::kProtocol);
        error.len = 8;
        deliver(error, end_ns, -1);
        return;
      }
      case FaultAction::kBusOff:
        break;
    }
  }
  for (int c = 0; c < copies; ++c) deliver(frame, end_ns, p.sender);
}

void VirtualBus::deliver(const CanFrame& frame, std::uint64_t at_ns, int sender) noexcept {
  const std::uint64_t at_us = (at_ns + 999) / 1000;  // visible from the next whole microsecond
  if (trace_ != nullptr) trace_->record(frame, at_us);
  for (const auto& port : ports_) {
    if (port->index_ != sender) port->push(frame, at_us);
  }
}

void VirtualBus::release_delayed(std::uint64_t up_to_ns) noexcept {
  for (std::size_t i = 0; i < delayed_.size();) {
    if (delayed_[i].release_ns <= up_to_ns) {
      const Delayed d = delayed_[i];
      delayed_.erase(delayed_.begin() + static_cast<std::ptrdiff_t>(i));
      deliver(d.frame, d.release_ns, d.sender);
    } else {
      ++i;
    }
  }
}

}  // namespace bmds::fw
