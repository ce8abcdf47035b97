// The commanded-acceleration meter of the Katana scenario: the change of the COMMAND velocity
// over the virtual time between COMMANDs, from the first COMMAND that moves (not the step from
// rest), with excluded windows counted in the overall figure only.
#include <catch2/catch.hpp>
#include <cstdint>

#include "bmds/firmware_sim/commanded_acceleration.hpp"

namespace {

/// The two things the meter reads of a JointController.
struct FakeController {
  struct Stats {
    std::uint64_t commands_sent = 0;
  };
  Stats counts;
  double velocity[2] = {};
  const Stats& stats() const { return counts; }
  double commanded_velocity_rad_s(int j) const { return velocity[j]; }
  void send(double v0, double v1) {
    velocity[0] = v0;
    velocity[1] = v1;
    ++counts.commands_sent;
  }
};

}  // namespace

TEST_CASE("the commanded acceleration is the largest velocity change per second between COMMANDs") {
  FakeController c;
  bmds::fw::CommandedAcceleration<2> meter;
  c.send(0.0, 0.0);  // holding
  meter.observe(c, 500, false);
  c.send(1.0, 0.0);  // from rest to f(start): not counted
  meter.observe(c, 1000, false);
  REQUIRE(meter.largest() == 0.0);
  meter.observe(c, 1500, false);  // a tick without a new COMMAND changes nothing
  c.send(1.0, -0.5);              // joint 2: -0.5 rad/s in 1 ms
  meter.observe(c, 2000, false);
  REQUIRE(meter.largest() == Approx(500.0).epsilon(1e-12));
  c.velocity[0] = 9.0;  // changed without a COMMAND: not what the arm was told
  meter.observe(c, 2500, false);
  REQUIRE(meter.largest() == Approx(500.0).epsilon(1e-12));
  c.send(-2.0, -0.5);  // joint 1: -3 rad/s (from the last COMMAND, not from 9) in 1 ms, excluded
  meter.observe(c, 3000, true);
  REQUIRE(meter.largest() == Approx(500.0).epsilon(1e-12));
  REQUIRE(meter.largest_overall() == Approx(3000.0).epsilon(1e-12));
  c.send(-2.0, 0.5);  // 1 rad/s over 2 ms (a missed cycle)
  meter.observe(c, 5000, false);
  REQUIRE(meter.largest() == Approx(500.0).epsilon(1e-12));
  c.send(-2.0, 2.5);
  meter.observe(c, 6000, false);
  REQUIRE(meter.largest() == Approx(2000.0).epsilon(1e-12));
}
