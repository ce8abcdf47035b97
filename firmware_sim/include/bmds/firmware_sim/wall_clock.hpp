// Wall-clock mode: absolute-deadline periodic wake-ups (clock_nanosleep TIMER_ABSTIME on
// CLOCK_MONOTONIC), wake-up latency statistics, overrun counting, and the real-time set-up
// (mlockall, SCHED_FIFO) that is attempted and only warned about when refused.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bmds::fw {

/// CLOCK_MONOTONIC [us]. Real-time safe: yes.
std::uint64_t monotonic_us() noexcept;

struct RealtimeSetup {
  bool memory_locked = false;
  bool fifo = false;
  std::string warnings;  ///< one line per refused request
};

/// mlockall(MCL_CURRENT | MCL_FUTURE) and SCHED_FIFO at `priority`. Real-time safe: no.
RealtimeSetup try_realtime(int priority);

class PeriodicTimer {
 public:
  /// Wakes every `period_us` from the next period on; keeps up to `max_samples` latencies.
  /// Real-time safe: no (reserves the sample store).
  PeriodicTimer(std::uint32_t period_us, std::size_t max_samples);
  /// Sleeps to the next absolute deadline; returns the deadline [us, CLOCK_MONOTONIC]. When the
  /// loop is late by a whole period or more, skipped deadlines count as overruns and the next
  /// deadline is re-based (no burst of catch-up cycles). Real-time safe: yes.
  std::uint64_t wait() noexcept;
  std::uint64_t overruns() const { return overruns_; }
  std::uint64_t wakeups() const { return wakeups_; }
  /// Wake-up latencies (actual wake - deadline) [ns], in order.
  const std::vector<std::int64_t>& latencies_ns() const { return latencies_; }

 private:
  std::uint64_t period_ns_;
  std::uint64_t next_ns_;
  std::uint64_t overruns_ = 0, wakeups_ = 0;
  std::vector<std::int64_t> latencies_;
};

struct LatencySummary {
  double p50_us = 0, p99_us = 0, max_us = 0, mean_us = 0;
  std::size_t samples = 0;
};

/// Percentiles of latency samples [ns]. Real-time safe: no.
LatencySummary summarize(std::vector<std::int64_t> samples_ns);

}  // namespace bmds::fw
