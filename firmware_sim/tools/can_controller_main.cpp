// bmds_can_controller: the joint controller on a SocketCAN interface, following a linear
// attractor to --target (the stand-in for a generated model in the VM tests). Two clocks:
// wall (absolute deadlines, overruns counted, mlockall/SCHED_FIFO attempted) and paced
// (bus_paced.hpp: virtual time advanced per SYNC once the nodes have answered, for tests on
// machines whose timing cannot be trusted, such as an emulated guest).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "bmds/firmware_sim/bus_paced.hpp"
#include "bmds/firmware_sim/katana_setup.hpp"
#include "bmds/firmware_sim/socketcan_port.hpp"
#include "bmds/firmware_sim/velocity_fields.hpp"
#include "bmds/firmware_sim/wall_clock.hpp"
#include "cli_args.hpp"

using namespace bmds::fw;

static const char kUsage[] =
    "usage: bmds_can_controller --iface IFACE --target q1,...,q6 [--duration-s S] [--gain G]\n"
    "                           [--period-us US] [--polls-per-cycle N] [--tolerance-rad R]\n"
    "                           [--expect-fault none|stale|silent|servo|checksum|bus|startup]\n"
    "                           [--feedback-timeout-ms MS] [--fault-after-s S] [--fault-before-s "
    "S]\n"
    "                           [--clock wall|paced] [--grace-ms MS]\n"
    "  --fault-after-s, --fault-before-s: the expected fault must come within [S, S'] (e.g.\n"
    "  from the injection time to the detection deadline).\n"
    "  --clock paced: virtual time, one period per SYNC once every node that answered the\n"
    "  previous SYNC has answered (run the servos with --clock paced too); a node that has not\n"
    "  answered within --grace-ms of wall-clock time (default 2000) is not waited for until it\n"
    "  answers again. Durations and timeouts are then in virtual time.\n"
    "  Exit 0 when the run ended as expected (converged within R without a fault, or the\n"
    "  expected fault), 1 otherwise, 2 for bad arguments.\n";

namespace {

ControllerFault parse_fault(const cli::Args& args) {
  const std::string s = args.text("expect-fault", "none");
  if (s == "none") return ControllerFault::kNone;
  if (s == "stale") return ControllerFault::kStaleFeedback;
  if (s == "silent") return ControllerFault::kSilentNode;
  if (s == "servo") return ControllerFault::kServoFault;
  if (s == "checksum") return ControllerFault::kChecksumError;
  if (s == "bus") return ControllerFault::kBusError;
  if (s == "startup") return ControllerFault::kStartupTimeout;
  args.die("--expect-fault: unknown fault '" + s + "'");
}

using Controller = JointController<katana::kJoints, LinearAttractorField<katana::kJoints>>;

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
  cli::Args args(argc, argv,
                 {"iface", "target", "duration-s", "gain", "period-us", "polls-per-cycle",
                  "tolerance-rad", "expect-fault", "feedback-timeout-ms", "fault-after-s",
                  "fault-before-s", "clock", "grace-ms"},
                 kUsage);
  if (!args.has("iface")) args.die("--iface is required");
  if (!args.has("target")) args.die("--target is required");
  const std::vector<double> target = args.numbers("target", katana::kJoints);
  if (!katana::within_limits(target.data())) args.die("--target: outside the joint limits");
  const double period = args.number("period-us", 1000);
  if (period < 250 || period > 100000) args.die("--period-us must be within 250..100000");
  const double polls = args.number("polls-per-cycle", 4);
  if (polls < 1 || polls > 20) args.die("--polls-per-cycle must be within 1..20");
  const double duration_s = args.number("duration-s", 4.0);
  if (duration_s <= 0 || duration_s > 86400) args.die("--duration-s must be within 0..86400");
  const double tolerance = args.number("tolerance-rad", 0.01);
  const ControllerFault expected = parse_fault(args);
  const std::string clock = args.text("clock", "wall");
  if (clock != "wall" && clock != "paced") args.die("--clock must be wall or paced");
  const double grace_ms = args.number("grace-ms", 2000);
  if (grace_ms < 1 || grace_ms > 600000) args.die("--grace-ms must be within 1..600000");

  LinearAttractorField<katana::kJoints> field;
  for (int j = 0; j < katana::kJoints; ++j) field.target_rad[j] = target[j];
  field.gain_per_s = args.number("gain", 1.5);

  const bool paced = clock == "paced";
  // Virtual time keeps the servos' timing: the configuration's 3 periods, as on the virtual
  // bus. A wall clock on a non-real-time kernel needs a looser default.
  const double feedback_timeout_ms = args.number("feedback-timeout-ms", paced ? 3e-3 * period : 20);
  if (feedback_timeout_ms < 1 || feedback_timeout_ms > 10000)
    args.die("--feedback-timeout-ms must be within 1..10000");
  const std::uint64_t t0 = monotonic_us();
  std::unique_ptr<SocketCanPort> port;
  try {
    port = std::make_unique<SocketCanPort>(args.text("iface", ""), t0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bmds_can_controller: %s\n", e.what());
    return 1;
  }
  InboxPort inbox(*port);
  if (!paced) std::fputs(try_realtime(80).warnings.c_str(), stderr);

  Controller controller;
  ControllerConfig<katana::kJoints> config =
      katana::controller_config(static_cast<std::uint32_t>(period));
  config.feedback_timeout_us = static_cast<std::uint32_t>(feedback_timeout_ms * 1000);
  config.startup_timeout_us = 3000000;
  const auto end_us = static_cast<std::uint64_t>(duration_s * 1e6);
  if (paced) {
    controller.configure(config, field, inbox, 0);
    run_paced(controller, *port, inbox, config, end_us, static_cast<int>(grace_ms));
  } else {
    controller.configure(config, field, *port, 0);
    run_wall_clock(controller, t0, static_cast<std::uint32_t>(period / polls), end_us);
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
  if (expected == ControllerFault::kNone && max_error > tolerance) {
    std::printf("controller: FAIL: not converged (%.5f > %.5f rad)\n", max_error, tolerance);
    return 1;
  }
  const double fault_after_s = args.number("fault-after-s", 0.0);
  const double fault_before_s = args.number("fault-before-s", 1e9);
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
