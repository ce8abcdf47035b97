// An in-process CAN FD bus on virtual time: frames are serialized with their worst-case
// duration (bus_load.hpp), arbitration lets the lowest identifier win, every other port
// receives a frame when its transmission ends. Fault rules drop, corrupt, repeat or delay
// frames, or replace them with error frames, deterministically (seeded). Nothing allocates
// after construction, so a whole simulated cycle can be checked for allocations.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "bmds/firmware_sim/bus_load.hpp"
#include "bmds/firmware_sim/can_port.hpp"
#include "bmds/firmware_sim/candump_log.hpp"
#include "bmds/runtime/random.hpp"

namespace bmds::fw {

enum class FaultAction : std::uint8_t {
  kDrop,        ///< the frame never arrives
  kCorrupt,     ///< payload byte `byte_index` is xored with `xor_mask` (CRC no longer matches)
  kDuplicate,   ///< the frame arrives twice
  kDelay,       ///< the frame arrives `delay_us` late
  kErrorFrame,  ///< the frame is destroyed; every port receives a protocol error frame
  kBusOff,      ///< at `from_us` every port receives a bus-off error frame (once)
};

struct FaultRule {
  FaultAction action = FaultAction::kDrop;
  std::uint32_t id = 0;        ///< frames with (frame.id & mask) == (id & mask) are affected
  std::uint32_t mask = 0x7FF;  ///< 0: every frame
  std::uint64_t from_us = 0;
  std::uint64_t to_us = UINT64_MAX;
  double probability = 1.0;  ///< per matching frame
  std::uint32_t delay_us = 0;
  int byte_index = 0;
  std::uint8_t xor_mask = 0x01;
};

struct VirtualBusStats {
  std::uint64_t frames = 0;   ///< frames transmitted
  std::uint64_t busy_ns = 0;  ///< time the bus was occupied
  std::uint64_t faults_applied = 0;
  std::uint64_t tx_overflows = 0;  ///< send() refused: transmit queue full
  std::uint64_t rx_overflows = 0;  ///< a port's receive queue was full (frame lost for it)
};

class VirtualBus;

/// One node's connection to the virtual bus.
class VirtualPort final : public CanPort {
 public:
  bool send(const CanFrame& frame, std::uint64_t now_us) noexcept override;
  bool receive(RxFrame& out) noexcept override;

 private:
  friend class VirtualBus;
  VirtualPort(VirtualBus* bus, int index, std::size_t capacity);
  void push(const CanFrame& frame, std::uint64_t timestamp_us) noexcept;

  VirtualBus* bus_;
  int index_;
  std::vector<RxFrame> ring_;
  std::size_t head_ = 0, count_ = 0;
};

class VirtualBus {
 public:
  struct Config {
    Bitrates rates;
    std::size_t rx_capacity = 256;
    std::size_t tx_capacity = 256;
    std::uint64_t seed = 1;  ///< for probabilistic fault rules
  };
  /// Real-time safe: no (allocates the queues).
  explicit VirtualBus(const Config& config);
  VirtualBus(const VirtualBus&) = delete;
  VirtualBus& operator=(const VirtualBus&) = delete;

  /// A new port; valid while the bus lives. Real-time safe: no.
  VirtualPort& add_port();
  /// Adds a fault rule. Real-time safe: no.
  void add_fault(const FaultRule& rule);
  /// Every frame as receivers see it (after fault rules) goes to `trace`. Real-time safe: no.
  void set_trace(TraceRecorder* trace) { trace_ = trace; }

  /// Runs the bus up to `now_us`: finishes transmissions, arbitrates, delivers. Call with
  /// non-decreasing times. Real-time safe: yes.
  void advance(std::uint64_t now_us) noexcept;

  const VirtualBusStats& stats() const { return stats_; }
  std::uint64_t now_us() const { return now_ns_ / 1000; }

 private:
  friend class VirtualPort;
  struct Pending {
    CanFrame frame;
    std::uint64_t enqueue_ns;
    std::uint64_t order;
    int sender;
  };
  struct Delayed {
    CanFrame frame;
    std::uint64_t release_ns;
    int sender;
  };
  bool enqueue(const CanFrame& frame, std::uint64_t now_us, int sender) noexcept;
  void finish(const Pending& p, std::uint64_t end_ns) noexcept;
  void deliver(const CanFrame& frame, std::uint64_t at_ns, int sender) noexcept;
  void release_delayed(std::uint64_t up_to_ns) noexcept;

  Config config_;
  std::vector<std::unique_ptr<VirtualPort>> ports_;
  std::vector<FaultRule> rules_;
  std::vector<bool> rule_fired_;
  std::vector<Pending> pending_;
  std::vector<Delayed> delayed_;
  bool busy_ = false;
  Pending current_{};
  std::uint64_t current_end_ns_ = 0;
  std::uint64_t bus_free_ns_ = 0;
  std::uint64_t now_ns_ = 0;
  std::uint64_t order_ = 0;
  bmds::Random<bmds::SplitMix64> rng_;
  TraceRecorder* trace_ = nullptr;
  VirtualBusStats stats_;
};

}  // namespace bmds::fw
