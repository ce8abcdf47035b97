// The cycle does not allocate: global operator new and (outside sanitizer builds) malloc are
// replaced by counting versions (tests/support/allocation_counter.cpp); thousands of simulated
// cycles of the whole cell (bus, six servos, the controller stepping a generated BM header,
// monitor, trace recorder) must leave the counters at zero, while positive controls inside
// the same counted region must trip them.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <vector>

#include "chain_d6_k15_float.hpp"
#include "katana_rig_fixture.hpp"
#include "support/allocation_counter.hpp"

using namespace bmds::fw;
using namespace bmds::fw::test;

namespace {

using bmds::test::count_allocations;

constexpr int kD = katana::kJoints;

// From the start Gaussian G^K of the generated model (d = 6, K = 15, float).
std::array<double, kD> chain_start() {
  std::array<double, kD> start{};
  const int last = chain6f::kNumGaussians - 1;
  for (int j = 0; j < kD; ++j)
    start[static_cast<std::size_t>(j)] =
        static_cast<double>(chain6f::kTarget[j] + chain6f::kMuX[last * kD + j]);
  return start;
}

/// A port that keeps every frame it sends in a growing vector: the classic real-time mistake,
/// an allocation inside the controller's cycle (JointController::poll -> send).
class LoggingPort final : public CanPort {
 public:
  explicit LoggingPort(CanPort& inner) : inner_(inner) {}
  bool send(const CanFrame& frame, std::uint64_t now_us) noexcept override {
    sent_.push_back(frame);  // std::bad_alloc would terminate: fine for a test
    return inner_.send(frame, now_us);
  }
  bool receive(RxFrame& out) noexcept override { return inner_.receive(out); }
  std::size_t sent() const { return sent_.size(); }

 private:
  CanPort& inner_;
  std::vector<CanFrame> sent_;
};

}  // namespace

TEST_CASE("thousands of cycles of the whole cell with a generated BM model allocate nothing") {
  // Configure (allocates): the cell, faults, a push, a reserved trace.
  const auto start = chain_start();
  auto rig = make_rig(chain6f::kModel, 5, 200000, start.data());
  FaultRule drop;
  drop.action = FaultAction::kDrop;
  drop.id = kFeedbackBaseId;
  drop.mask = 0x780;
  drop.probability = 0.01;
  rig->add_fault(drop);
  rig->add_push(1, ExternalPush{1000000, 0.2, 0.0, 50000});
  rig->run_until(100000);  // start-up
  REQUIRE(rig->controller().state() == ControllerState::kRunning);

  const long during_cycles = count_allocations([&] { rig->run_until(3000000); });
  REQUIRE(rig->controller().fault().reason == ControllerFault::kNone);
  REQUIRE(rig->controller().stats().cycles > 2900);
  REQUIRE(rig->controller().stats().resyncs >= 1);  // the push path ran too
  REQUIRE(during_cycles == 0);

  // The fault reaction path (stop, hold, disable) does not allocate either.
  FaultRule kill;
  kill.action = FaultAction::kDrop;
  kill.id = kFeedbackBaseId + 2;
  kill.from_us = 3100000;
  rig->add_fault(kill);
  const long during_stop = count_allocations([&] { rig->run_until(4000000); });
  REQUIRE(rig->controller().state() == ControllerState::kStopped);
  REQUIRE(during_stop == 0);
}

TEST_CASE("positive controls: the counters do trip") {
  const long vector_allocations = count_allocations([] {
    std::vector<int> v;
    v.push_back(1);
    REQUIRE(v.size() == 1);
  });
  REQUIRE(vector_allocations >= 1);
  if (bmds::test::counts_malloc()) {
    const long malloc_allocations = count_allocations([] {
      void* volatile p = std::malloc(64);
      std::free(p);
    });
    REQUIRE(malloc_allocations == 1);
  }
  // And an allocation inside the controller's cycle is seen: the same cell, with the
  // controller sending through LoggingPort.
  const auto start = chain_start();
  VirtualBus bus(VirtualBus::Config{Bitrates{}, 512, 256, 1});
  CanPort& controller_port = bus.add_port();
  std::vector<std::unique_ptr<ServoNode>> servos;
  for (int j = 0; j < kD; ++j) {
    servos.push_back(std::make_unique<ServoNode>(
        servo_params(katana::kArm, j + 1, start[static_cast<std::size_t>(j)]), bus.add_port()));
  }
  LoggingPort logging(controller_port);
  JointController<kD, chain6f::View> controller;
  controller.configure(controller_config(katana::kArm), chain6f::kModel, logging, 0);
  std::uint64_t now_us = 0;
  const auto run_until = [&](std::uint64_t end_us) {
    for (; now_us < end_us; now_us += 10) {
      bus.advance(now_us);
      for (auto& servo : servos) servo->step(now_us);
      controller.poll(now_us);
    }
  };
  run_until(100000);
  REQUIRE(controller.state() == ControllerState::kRunning);
  const std::size_t sent_before = logging.sent();
  const long in_cycles = count_allocations([&] { run_until(200000); });
  REQUIRE(logging.sent() > sent_before + 100);
  REQUIRE(in_cycles >= 1);
}
