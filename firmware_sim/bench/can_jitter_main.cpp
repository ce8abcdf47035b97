// bmds_can_jitter: the wall-clock benchmark of the control loop. Every 1 ms (absolute deadlines,
// clock_nanosleep) it wakes up and runs one millisecond of the whole simulated cell (virtual
// bus, six servo nodes, the controller following its DS); it records the wake-up latency (what
// cyclictest measures for an empty loop) and the time the cycle's work takes, and counts
// overruns. A benchmark, not a test: it prints numbers, it asserts nothing.
#include <cstdio>
#include <ctime>
#include <optional>
#include <vector>

#include "../tools/tool_cli.hpp"
#include "bmds/firmware_sim/katana_setup.hpp"
#include "bmds/firmware_sim/linear_attractor.hpp"
#include "bmds/firmware_sim/virtual_rig.hpp"
#include "bmds/firmware_sim/wall_clock.hpp"

using namespace bmds::fw;

namespace {

std::uint64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000u +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Wall-clock jitter of the 1 kHz control loop over the simulated cell (prints "
      "numbers, asserts nothing)."};
  double duration_s = 10, period = 1000;
  app.add_option("--duration-s", duration_s, "Run time, in (0, 3600]; 60 for the full run")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--period-us", period, "Loop period")
      ->check(CLI::Range(100.0, 100000.0))
      ->capture_default_str();
  const auto check = [&] {
    if (!(duration_s > 0 && duration_s <= 3600))
      cli::refuse("--duration-s", "must be within (0, 3600]");
  };
  if (const std::optional<int> exit = cli::parse(app, argc, argv, check)) return *exit;
  const auto period_us = static_cast<std::uint32_t>(period);

  // A cell whose target keeps moving (the DS never rests), so every cycle does real work.
  const double start[katana::kJoints] = {0.8, 0.4, 1.2, 0.9, -0.3, 0.2};
  const double target[katana::kJoints] = {-0.7, 0.7, 0.9, 1.1, 0.4, 0.5};
  const LinearAttractorModel<katana::kJoints> model(target, 1.0);
  ServoParams servos[katana::kJoints];
  for (int j = 0; j < katana::kJoints; ++j) servos[j] = servo_params(katana::kArm, j + 1, start[j]);
  VirtualRig<katana::kJoints, LinearAttractorModel<katana::kJoints>> rig(
      RigOptions{}, servos, controller_config(katana::kArm, period_us), model);

  const RealtimeSetup rt = try_realtime(80);
  std::fputs(rt.warnings.c_str(), stderr);
  const auto cycles = static_cast<std::size_t>(duration_s * 1e6 / period);
  std::vector<std::int64_t> work_ns;
  work_ns.reserve(cycles);
  PeriodicTimer timer(period_us, cycles);
  std::uint64_t virtual_us = 0;
  for (std::size_t i = 0; i < cycles; ++i) {
    timer.wait();
    const std::uint64_t t0 = now_ns();
    virtual_us += period_us;
    rig.run_until(virtual_us);  // one period of the whole cell
    work_ns.push_back(static_cast<std::int64_t>(now_ns() - t0));
  }
  const LatencySummary wake = summarize(timer.latencies_ns());
  const LatencySummary work = summarize(work_ns);
  std::printf("bmds_can_jitter: %zu cycles at %u us, mlockall %s, SCHED_FIFO %s\n", cycles,
              period_us, rt.memory_locked ? "yes" : "refused", rt.fifo ? "yes" : "refused");
  std::printf("%-26s %9s %9s %9s %9s\n", "", "p50.us", "p99.us", "max.us", "overruns");
  std::printf("%-26s %9.1f %9.1f %9.1f %9llu\n", "bmds loop wake-up latency", wake.p50_us,
              wake.p99_us, wake.max_us, static_cast<unsigned long long>(timer.overruns()));
  std::printf("%-26s %9.1f %9.1f %9.1f %9s\n", "bmds cycle work (6 servos)", work.p50_us,
              work.p99_us, work.max_us, "-");
  std::printf("controller: state %s, %llu cycles, fault %s\n", to_string(rig.controller().state()),
              static_cast<unsigned long long>(rig.controller().stats().cycles),
              to_string(rig.controller().fault().reason));
  return 0;
}
