// bmds_can_controller: the joint controller on a SocketCAN interface, following a linear
// attractor to --target (a one-Gaussian model stepped by the runtime, the stand-in for a
// generated model in the VM tests). Two clocks:
// wall (absolute deadlines, overruns counted, mlockall/SCHED_FIFO attempted) and paced
// (bus_paced.hpp: virtual time advanced per SYNC once the nodes have answered, for tests on
// machines whose timing cannot be trusted, such as an emulated guest).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "bmds/firmware_sim/bus_paced.hpp"
#include "bmds/firmware_sim/katana_setup.hpp"
#include "bmds/firmware_sim/linear_attractor.hpp"
#include "bmds/firmware_sim/socketcan_port.hpp"
#include "bmds/firmware_sim/wall_clock.hpp"
#include "tool_cli.hpp"

using namespace bmds::fw;

namespace {

// The names of --expect-fault.
const std::map<std::string, ControllerFault> kFaultNames = {
    {"none", ControllerFault::kNone},
    {"stale", ControllerFault::kStaleFeedback},
    {"silent", ControllerFault::kSilentNode},
    {"servo", ControllerFault::kServoFault},
    {"checksum", ControllerFault::kChecksumError},
    {"bus", ControllerFault::kBusError},
    {"startup", ControllerFault::kStartupTimeout}};

struct Options {
  std::string iface;
  std::vector<double> target;
  double duration_s = 4.0;
  double gain_per_s = 1.5;
  double period_us = 1000;
  double polls_per_cycle = 4;
  double tolerance_rad = 0.01;
  std::string expect_fault = "none";  ///< a key of kFaultNames
  double feedback_timeout_ms = -1;    ///< < 0: 3 periods with the paced clock, else 20 ms
  double fault_after_s = 0.0;
  double fault_before_s = 1e9;
  std::string clock = "wall";
  double grace_ms = 2000;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--iface", o.iface, "SocketCAN interface (vcan0, can0)")->required();
  app.add_option("--target", o.target, "Target joint angles q1,...,q6 [rad], within the limits")
      ->required()
      ->delimiter(',')
      ->expected(katana::kJoints)
      ->check(cli::finite());
  app.add_option("--duration-s", o.duration_s, "Run time, in (0, 86400]")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--gain", o.gain_per_s, "Gain of the linear attractor [1/s]")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--period-us", o.period_us, "Control period")
      ->check(CLI::Range(250.0, 100000.0))
      ->capture_default_str();
  app.add_option("--polls-per-cycle", o.polls_per_cycle, "Wall clock: polls of the bus per period")
      ->check(CLI::Range(1.0, 20.0))
      ->capture_default_str();
  app.add_option("--tolerance-rad", o.tolerance_rad, "Converged: every joint within this")
      ->check(cli::finite())
      ->capture_default_str();
  std::vector<std::string> fault_names;
  for (const auto& entry : kFaultNames) fault_names.push_back(entry.first);
  app.add_option("--expect-fault", o.expect_fault, "The fault the run must end with")
      ->check(CLI::IsMember(fault_names))
      ->capture_default_str();
  app.add_option("--feedback-timeout-ms", o.feedback_timeout_ms,
                 "Feedback older than this is stale; default 3 periods with --clock paced, "
                 "else 20")
      ->check(CLI::Range(1.0, 10000.0));
  app.add_option("--fault-after-s", o.fault_after_s,
                 "The expected fault must come at or after S (e.g. the injection time)")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--fault-before-s", o.fault_before_s,
                 "... and before S (e.g. the detection deadline)")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--clock", o.clock,
                 "paced: virtual time, one period per SYNC once every node that answered the "
                 "previous SYNC has answered (run the servos with --clock paced too); durations "
                 "and timeouts are then virtual")
      ->check(CLI::IsMember({"wall", "paced"}))
      ->capture_default_str();
  app.add_option("--grace-ms", o.grace_ms,
                 "Paced clock: a node that has not answered within this much wall-clock time is "
                 "not waited for until it answers again")
      ->check(CLI::Range(1.0, 600000.0))
      ->capture_default_str();
}

void check_options(Options& o) {
  if (!katana::within_limits(o.target.data())) cli::refuse("--target", "outside the joint limits");
  if (!(o.duration_s > 0 && o.duration_s <= 86400))
    cli::refuse("--duration-s", "must be within (0, 86400]");
  // Virtual time keeps the servos' timing: the configuration's 3 periods, as on the virtual
  // bus. A wall clock on a non-real-time kernel needs a looser default.
  if (o.feedback_timeout_ms < 0)
    o.feedback_timeout_ms = o.clock == "paced" ? 3e-3 * o.period_us : 20;
  if (!(o.feedback_timeout_ms >= 1 && o.feedback_timeout_ms <= 10000))
    cli::refuse("--feedback-timeout-ms", "must be within 1..10000");
}

using Model = LinearAttractorModel<katana::kJoints>;
using Controller = JointController<katana::kJoints, Model>;

/// Wall clock: polls at absolute deadlines; prints the wake-up latencies.
void run_wall_clock(Controller& controller, std::uint64_t t0, std::uint32_t tick_us,
                    std::uint64_t end_us) {
  PeriodicTimer timer(tick_us, static_cast<std::size_t>(end_us / tick_us + 16));
  for (;;) {
    timer.wait();
    const std::uint64_t now = monotonic_us() - t0;
    if (now >= end_us) break;
    controller.poll(now);
  }
  const LatencySummary lat = summarize(timer.latencies_ns());
  std::printf(
      "controller: wake-up latency p50 %.1f us p99 %.1f us max %.1f us, overruns %llu of %llu, "
      "missed cycles %llu\n",
      lat.p50_us, lat.p99_us, lat.max_us, static_cast<unsigned long long>(timer.overruns()),
      static_cast<unsigned long long>(timer.wakeups()),
      static_cast<unsigned long long>(controller.stats().missed_cycles));
}

/// Bus-paced virtual time: SYNC at n x period, the compute phase once the answers are in.
void run_paced(Controller& controller, SocketCanPort& bus, InboxPort& inbox,
               const ControllerConfig<katana::kJoints>& config, std::uint64_t end_us,
               int grace_ms) {
  const std::uint64_t wall0 = monotonic_us();
  unsigned awaited = all_nodes(katana::kJoints);
  std::uint64_t cycles = 0, graces = 0;
  for (std::uint64_t t = 0; t <= end_us; t += config.period_us, ++cycles) {
    controller.poll(t);
    const unsigned answered = collect_feedback(bus, inbox, awaited, grace_ms, t);
    if ((answered & awaited) != awaited) ++graces;
    awaited = answered;  // who missed this SYNC is awaited again once it answers
    controller.poll(t + config.compute_offset_us);
  }
  const double wall_s = static_cast<double>(monotonic_us() - wall0) * 1e-6;
  std::printf(
      "controller: paced: %llu cycles in %.1f s wall-clock, %llu waits ended by the grace\n",
      static_cast<unsigned long long>(cycles), wall_s, static_cast<unsigned long long>(graces));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The joint controller on a SocketCAN interface, following a linear attractor to "
      "--target. Exit 0 when the run ended as expected (converged within "
      "--tolerance-rad without a fault, or the expected fault in its window), 1 "
      "otherwise, 2 for bad arguments."};
  Options o;
  add_options(app, o);
  if (const std::optional<int> exit = cli::parse(app, argc, argv, [&] { check_options(o); }))
    return *exit;
  const std::vector<double>& target = o.target;
  const double period = o.period_us;
  const ControllerFault expected = kFaultNames.at(o.expect_fault);

  const Model model(target.data(), o.gain_per_s);

  const bool paced = o.clock == "paced";
  const std::uint64_t t0 = monotonic_us();
  std::unique_ptr<SocketCanPort> port;
  try {
    port = std::make_unique<SocketCanPort>(o.iface, t0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bmds_can_controller: %s\n", e.what());
    return 1;
  }
  InboxPort inbox(*port);
  if (!paced) std::fputs(try_realtime(80).warnings.c_str(), stderr);

  Controller controller;
  ControllerConfig<katana::kJoints> config =
      controller_config(katana::kArm, static_cast<std::uint32_t>(period));
  config.feedback_timeout_us = static_cast<std::uint32_t>(o.feedback_timeout_ms * 1000);
  config.startup_timeout_us = 3000000;
  const auto end_us = static_cast<std::uint64_t>(o.duration_s * 1e6);
  if (paced) {
    controller.configure(config, model, inbox, 0);
    run_paced(controller, *port, inbox, config, end_us, static_cast<int>(o.grace_ms));
  } else {
    controller.configure(config, model, *port, 0);
    run_wall_clock(controller, t0, static_cast<std::uint32_t>(period / o.polls_per_cycle), end_us);
  }

  double max_error = 0.0;
  for (int j = 0; j < katana::kJoints; ++j)
    max_error = std::fmax(max_error, std::fabs(controller.measured_rad(j) - target[j]));
  char text[256];
  controller.describe_fault(text, sizeof text);
  const ControllerStats& s = controller.stats();
  std::printf(
      "controller: state %s; %s\ncontroller: cycles %llu commands %llu late_feedback %llu "
      "repeated %llu checksum_errors %llu bus_errors %llu max_error %.5f rad\n",
      to_string(controller.state()), text, static_cast<unsigned long long>(s.cycles),
      static_cast<unsigned long long>(s.commands_sent),
      static_cast<unsigned long long>(s.late_feedback),
      static_cast<unsigned long long>(s.repeated_frames),
      static_cast<unsigned long long>(s.checksum_errors),
      static_cast<unsigned long long>(s.bus_errors), max_error);
  if (controller.fault().reason != expected) {
    std::printf("controller: FAIL: expected fault '%s', got '%s'\n", to_string(expected),
                to_string(controller.fault().reason));
    return 1;
  }
  if (expected == ControllerFault::kNone && max_error > o.tolerance_rad) {
    std::printf("controller: FAIL: not converged (%.5f > %.5f rad)\n", max_error, o.tolerance_rad);
    return 1;
  }
  const double fault_after_s = o.fault_after_s;
  const double fault_before_s = o.fault_before_s;
  const double fault_s = static_cast<double>(controller.fault().at_us) * 1e-6;
  if (expected != ControllerFault::kNone &&
      !(fault_s >= fault_after_s && fault_s < fault_before_s)) {
    std::printf("controller: FAIL: the fault came at %.6f s, outside [%.3f, %.3f) s\n", fault_s,
                fault_after_s, fault_before_s);
    return 1;
  }
  if (expected != ControllerFault::kNone && controller.state() != ControllerState::kStopped) {
    std::printf("controller: FAIL: fault reaction did not end in 'stopped'\n");
    return 1;
  }
  std::printf("controller: OK\n");
  return 0;
}
