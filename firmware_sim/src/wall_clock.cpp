#include "bmds/firmware_sim/wall_clock.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

namespace bmds::fw {

namespace {

std::uint64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000u +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace

std::uint64_t monotonic_us() noexcept {
  return monotonic_ns() / 1000u;
}

RealtimeSetup try_realtime(int priority) {
  RealtimeSetup setup;
  setup.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!setup.memory_locked)
    setup.warnings += std::string("warning: mlockall refused (") + std::strerror(errno) +
                      "): page faults may add latency\n";
  sched_param param{};
  param.sched_priority = priority;
  setup.fifo = sched_setscheduler(0, SCHED_FIFO, &param) == 0;
  if (!setup.fifo)
    setup.warnings += std::string("warning: SCHED_FIFO refused (") + std::strerror(errno) +
                      "): running with the default scheduler\n";
  return setup;
}

PeriodicTimer::PeriodicTimer(std::uint32_t period_us, std::size_t max_samples)
    : period_ns_(static_cast<std::uint64_t>(period_us) * 1000u) {
  latencies_.reserve(max_samples);
  next_ns_ = monotonic_ns() + period_ns_;
}

std::uint64_t PeriodicTimer::wait() noexcept {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(next_ns_ / 1000000000u);
  deadline.tv_nsec = static_cast<long>(next_ns_ % 1000000000u);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
  const std::uint64_t now = monotonic_ns();
  const std::uint64_t this_deadline = next_ns_;
  if (latencies_.size() < latencies_.capacity())
    latencies_.push_back(static_cast<std::int64_t>(now - this_deadline));
  ++wakeups_;
  next_ns_ += period_ns_;
  if (now >= next_ns_) {  // missed at least one whole deadline
    const std::uint64_t missed = (now - next_ns_) / period_ns_ + 1;
    overruns_ += missed;
    next_ns_ += missed * period_ns_;
  }
  return this_deadline / 1000u;
}

LatencySummary summarize(std::vector<std::int64_t> samples_ns) {
  LatencySummary s;
  s.samples = samples_ns.size();
  if (samples_ns.empty()) return s;
  std::sort(samples_ns.begin(), samples_ns.end());
  auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(q * static_cast<double>(samples_ns.size() - 1) + 0.5);
    return static_cast<double>(samples_ns[i]) / 1e3;
  };
  s.p50_us = at(0.50);
  s.p99_us = at(0.99);
  s.max_us = static_cast<double>(samples_ns.back()) / 1e3;
  double sum = 0;
  for (auto v : samples_ns) sum += static_cast<double>(v);
  s.mean_us = sum / static_cast<double>(samples_ns.size()) / 1e3;
  return s;
}

}  // namespace bmds::fw
