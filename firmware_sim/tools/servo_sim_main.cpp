// bmds_servo_sim: the six Katana-like servo nodes on a SocketCAN interface, one socket per node
// as six separate controllers on the bus would have. Two clocks: wall (each node polls its own
// socket every --tick-us) and paced (bus_paced.hpp: virtual time from the SYNCs seen; one
// socket receives for all nodes, so that every node sees every frame at the same virtual time).
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "bmds/firmware_sim/bus_paced.hpp"
#include "bmds/firmware_sim/katana_setup.hpp"
#include "bmds/firmware_sim/socketcan_port.hpp"
#include "bmds/firmware_sim/wall_clock.hpp"
#include "tool_cli.hpp"

using namespace bmds::fw;

namespace {

struct Options {
  std::string iface;
  double duration_s = 5.0;
  std::vector<double> start = std::vector<double>(katana::kJoints, 0.0);
  double tick_us = 200.0;
  std::vector<double> push;    ///< joint (1..6), time [s], displacement [rad]; empty: none
  double silent_after_s = -1;  ///< < 0: duration_s + 1 (never)
  double watchdog_ms = 20;
  double corrupt_at_s = -1;
  std::string clock = "wall";
  double period_us = 1000;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--iface", o.iface, "SocketCAN interface (vcan0, can0)")->required();
  app.add_option("--duration-s", o.duration_s, "Run time, in (0, 86400]")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--start", o.start, "Initial joint angles q1,...,q6 [rad]")
      ->delimiter(',')
      ->expected(katana::kJoints)
      ->check(cli::finite());
  app.add_option("--tick-us", o.tick_us, "Wall clock: each node polls its socket this often")
      ->check(CLI::Range(10.0, 10000.0))
      ->capture_default_str();
  app.add_option("--push", o.push, "JOINT,AT_S,RAD: drag a joint by RAD over 50 ms at AT_S")
      ->delimiter(',')
      ->expected(3)
      ->check(cli::finite());
  app.add_option("--silent-after-s", o.silent_after_s,
                 "All nodes stop sending and receiving at S (a node failure); default: never")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--watchdog-ms", o.watchdog_ms, "A node stops without a COMMAND for this long")
      ->check(CLI::Range(1.0, 10000.0))
      ->capture_default_str();
  app.add_option("--corrupt-at-s", o.corrupt_at_s,
                 "The first FEEDBACK of node 1 after S leaves with one payload bit flipped (a "
                 "fault only the payload checksum catches)")
      ->check(cli::finite());
  app.add_option("--clock", o.clock,
                 "paced: virtual time, SYNC n at (n - 1) x --period-us; prints 'servo sim: "
                 "ready' once listening, ends after the SYNC at --duration-s or when the bus has "
                 "been quiet for 10 s of wall-clock time; every time above is then virtual")
      ->check(CLI::IsMember({"wall", "paced"}))
      ->capture_default_str();
  app.add_option("--period-us", o.period_us, "Paced clock: virtual time between SYNCs")
      ->check(CLI::Range(250.0, 100000.0))
      ->capture_default_str();
}

void check_options(Options& o) {
  if (!(o.duration_s > 0 && o.duration_s <= 86400))
    cli::refuse("--duration-s", "must be within (0, 86400]");
  if (o.silent_after_s < 0) o.silent_after_s = o.duration_s + 1.0;
  if (!o.push.empty()) {
    const int joint = static_cast<int>(o.push[0]);
    if (joint < 1 || joint > katana::kJoints) cli::refuse("--push", "joint must be 1..6");
    if (!(o.push[1] >= 0 && o.push[1] <= 86400))
      cli::refuse("--push", "time must be within 0..86400 s");
    if (!(std::fabs(o.push[2]) <= 3.0))
      cli::refuse("--push", "displacement must be within -3..3 rad");
  }
}

/// Flips one payload bit of the first FEEDBACK sent at or after `at_us` (fault injection on a
/// real bus, where the CAN controller's own CRC would otherwise protect the frame).
class CorruptingPort final : public bmds::fw::CanPort {
 public:
  CorruptingPort(bmds::fw::CanPort& inner, std::uint64_t at_us) : inner_(inner), at_us_(at_us) {}
  bool send(const bmds::fw::CanFrame& frame, std::uint64_t now_us) noexcept override {
    int node = 0;
    if (!done_ && now_us >= at_us_ &&
        bmds::fw::classify(frame.id, &node) == bmds::fw::MessageKind::kFeedback) {
      done_ = true;
      bmds::fw::CanFrame bad = frame;
      bad.data[5] = static_cast<std::uint8_t>(bad.data[5] ^ 0x04u);
      return inner_.send(bad, now_us);
    }
    return inner_.send(frame, now_us);
  }
  bool receive(bmds::fw::RxFrame& out) noexcept override { return inner_.receive(out); }

 private:
  bmds::fw::CanPort& inner_;
  std::uint64_t at_us_;
  bool done_ = false;
};

using Nodes = std::vector<std::unique_ptr<ServoNode>>;

void run_wall_clock(Nodes& nodes, std::uint64_t t0, double tick_us, std::uint64_t end_us,
                    std::uint64_t silent_us) {
  PeriodicTimer timer(static_cast<std::uint32_t>(tick_us), 0);
  for (;;) {
    timer.wait();
    const std::uint64_t now = monotonic_us() - t0;
    if (now >= end_us) break;
    if (now >= silent_us) continue;  // the nodes died: no frames in or out
    for (auto& node : nodes) node->step(now);
  }
  std::printf("servo sim: overruns %llu\n", static_cast<unsigned long long>(timer.overruns()));
}

/// Virtual time from the SYNCs: each frame reaches every node's inbox at the time the
/// controller sent it, and the nodes run on until their answers are out.
void run_paced(Nodes& nodes, std::vector<std::unique_ptr<InboxPort>>& inboxes, SocketCanPort& bus,
               std::uint32_t period_us, std::uint64_t end_us, std::uint64_t silent_us) {
  constexpr std::uint64_t kAnswerUs = 200;  // receive + transmit latency, with room
  constexpr int kQuietMs = 10000;
  SyncClock clock(period_us, period_us * 3 / 4);
  std::uint64_t now = 0;
  const auto advance = [&](std::uint64_t t) {
    if (t <= now) return;
    now = t;
    for (auto& node : nodes) node->step(now);
  };
  std::printf("servo sim: ready\n");
  std::fflush(stdout);
  bool done = false;
  while (!done) {
    if (!bus.wait_readable(kQuietMs)) {
      std::printf("servo sim: the bus was quiet for %d ms: ending\n", kQuietMs);
      break;
    }
    RxFrame rx;
    while (!done && bus.receive(rx)) {
      const std::uint64_t sent = clock.sent_at_us(rx.frame);
      done = rx.frame.id == kSyncId && sent >= end_us;
      if (sent >= silent_us) continue;  // the nodes died: no frames in or out
      advance(sent);
      for (auto& inbox : inboxes) inbox->push(rx.frame, now);
      advance(now + kAnswerUs);
    }
  }
  std::printf("servo sim: paced: %llu SYNCs seen, virtual time %.3f s\n",
              static_cast<unsigned long long>(clock.syncs()), static_cast<double>(now) * 1e-6);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Simulates the six joint servos of the Katana-like arm on a SocketCAN interface, "
      "one socket per node. Exit 0 after the run, 1 when the interface cannot be used, "
      "2 for bad arguments."};
  Options o;
  add_options(app, o);
  if (const std::optional<int> exit = cli::parse(app, argc, argv, [&] { check_options(o); }))
    return *exit;
  const std::string& iface = o.iface;
  const bool paced = o.clock == "paced";
  const std::uint64_t t0 = monotonic_us();
  std::vector<std::unique_ptr<SocketCanPort>> ports;
  std::vector<std::unique_ptr<InboxPort>> inboxes;
  std::unique_ptr<SocketCanPort> bus;
  Nodes nodes;
  std::unique_ptr<CorruptingPort> corrupting;
  // A servo only listens to CONTROL, SYNC and COMMAND (its CAN controller's filter).
  const std::uint32_t ids[3] = {kControlId, kSyncId, kCommandId};
  const std::uint32_t masks[3] = {0x7FF, 0x7FF, 0x7FF};
  try {
    if (paced) {
      bus = std::make_unique<SocketCanPort>(iface, t0);
      bus->set_filters(ids, masks, 3);
    }
    for (int j = 0; j < katana::kJoints; ++j) {
      ports.push_back(std::make_unique<SocketCanPort>(iface, t0));
      ports.back()->set_filters(ids, masks, paced ? 0 : 3);  // paced: receives through `bus`
      ServoParams params = servo_params(katana::kArm, j + 1, o.start[j]);
      params.watchdog_timeout_us = static_cast<std::uint32_t>(o.watchdog_ms * 1000);
      CanPort* port = ports.back().get();
      if (paced) {
        inboxes.push_back(std::make_unique<InboxPort>(*port));
        port = inboxes.back().get();
      }
      if (j == 0 && o.corrupt_at_s >= 0) {
        corrupting = std::make_unique<CorruptingPort>(
            *port, static_cast<std::uint64_t>(o.corrupt_at_s * 1e6));
        port = corrupting.get();
      }
      nodes.push_back(std::make_unique<ServoNode>(params, *port));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bmds_servo_sim: %s\n", e.what());
    return 1;
  }
  if (!o.push.empty()) {
    // Dragged over 50 ms (a shove), not teleported: the controller rejects jumps.
    const int joint = static_cast<int>(o.push[0]);
    nodes[joint - 1]->add_push(
        ExternalPush{static_cast<std::uint64_t>(o.push[1] * 1e6), o.push[2], 0, 50000});
  }
  if (!paced) std::fputs(try_realtime(70).warnings.c_str(), stderr);
  const SocketCanPort& rx_port = paced ? *bus : *ports[0];
  std::fprintf(stderr, "bmds_servo_sim: %s, receive buffer %d bytes%s\n", iface.c_str(),
               rx_port.receive_buffer_bytes(),
               rx_port.receive_buffer_forced() ? " (SO_RCVBUFFORCE)" : " (SO_RCVBUF)");

  const auto end_us = static_cast<std::uint64_t>(o.duration_s * 1e6);
  const auto silent_us = static_cast<std::uint64_t>(o.silent_after_s * 1e6);
  if (paced)
    run_paced(nodes, inboxes, *bus, static_cast<std::uint32_t>(o.period_us), end_us, silent_us);
  else
    run_wall_clock(nodes, t0, o.tick_us, end_us, silent_us);
  for (int j = 0; j < katana::kJoints; ++j) {
    const ServoNode& n = *nodes[j];
    std::printf(
        "servo %d: state %d fault %d angle %.4f rad commands %llu repeated %llu bad %llu "
        "rx-overflows %llu\n",
        j + 1, static_cast<int>(n.state()), static_cast<int>(n.fault()), n.angle_rad(),
        static_cast<unsigned long long>(n.stats().commands_applied),
        static_cast<unsigned long long>(n.stats().commands_repeated),
        static_cast<unsigned long long>(n.stats().bad_frames),
        static_cast<unsigned long long>(n.stats().rx_overflows));
  }
  return 0;
}
