// Fault injection on the virtual bus: each fault of docs/firmware-sim.md triggers the specified
// reaction (controlled stop, hold, disable) with the right reason, and nothing outside the
// limits is ever commanded. Tolerable disturbances (sparse drops, short delays, repeats) do not.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "katana_rig_fixture.hpp"

using namespace bmds::fw;
using namespace bmds::fw::test;

namespace {

FaultRule rule(FaultAction action, std::uint32_t id, std::uint32_t mask = 0x7FF,
               std::uint64_t from_us = 0, std::uint64_t to_us = UINT64_MAX) {
  FaultRule r;
  r.action = action;
  r.id = id;
  r.mask = mask;
  r.from_us = from_us;
  r.to_us = to_us;
  return r;
}

/// After the fault: the arm comes to rest, the controller ends in kStopped having disabled the
/// servos, no command ever left the limits.
template <typename R>
void require_safe_stop(R& rig, ControllerFault reason, int node, std::uint64_t after_us,
                       std::uint64_t before_us) {
  auto& c = rig.controller();
  char text[256];
  c.describe_fault(text, sizeof text);
  INFO(text);
  REQUIRE(c.fault().reason == reason);
  if (node >= 0) REQUIRE(c.fault().node == node);
  REQUIRE(c.fault().at_us >= after_us);
  REQUIRE(c.fault().at_us <= before_us);
  REQUIRE(c.state() == ControllerState::kStopped);
  REQUIRE(rig.monitor().violations() == 0);
  for (int j = 0; j < katana::kJoints; ++j) {
    INFO("joint " << j + 1);
    REQUIRE(rig.servo(j).state() != NodeState::kOperational);  // braked (disabled or faulted)
    REQUIRE(rig.servo(j).velocity_rad_s() == 0.0);
    REQUIRE(rig.servo(j).stats().setpoints_clamped == 0);
    REQUIRE(rig.servo(j).angle_rad() >= katana::kMinAngleRad[j]);  // a push may reach a stop
    REQUIRE(rig.servo(j).angle_rad() <= katana::kMaxAngleRad[j]);
  }
}

/// The attractor as a view over arrays the test owns, so that it can overwrite them mid-motion
/// (a model corrupted in memory).
struct CorruptibleAttractor {
  double target[katana::kJoints] = {}, mu[katana::kJoints] = {},
         inv_chol[katana::kJoints * katana::kJoints] = {}, log_norm[1] = {},
         a[katana::kJoints * katana::kJoints] = {}, b[katana::kJoints] = {},
         normal[katana::kJoints] = {1.0}, plane_slope[1] = {};
  int parent[1] = {-1}, first_child[1] = {-1}, next_sibling[1] = {-1};
  CorruptibleAttractor() {
    for (int j = 0; j < katana::kJoints; ++j) {
      target[j] = kTarget[j];
      inv_chol[j * katana::kJoints + j] = 1.0;
      a[j * katana::kJoints + j] = -1.5;
    }
  }
  bmds::ModelView<double, katana::kJoints, 1> view() const {
    return {katana::kJoints,
            1,
            target,
            mu,
            inv_chol,
            log_norm,
            a,
            b,
            normal,
            -1e300,
            parent,
            first_child,
            next_sibling,
            bmds::FieldForm::kPaper,
            0.0,
            plane_slope,
            0.0,
            nullptr,
            0.0,
            0.0};
  }
};

}  // namespace

TEST_CASE("sparse drops, short delays and repeats are tolerated") {
  const std::uint64_t seed = 3;
  INFO("seed " << seed);
  auto rig = make_rig(attractor(), seed);
  FaultRule drop = rule(FaultAction::kDrop, kFeedbackBaseId, 0x780);
  drop.probability = 0.01;
  rig->add_fault(drop);
  FaultRule delay = rule(FaultAction::kDelay, kFeedbackBaseId + 2);
  delay.delay_us = 100;  // still before the compute point of the cycle
  rig->add_fault(delay);
  rig->add_fault(rule(FaultAction::kDuplicate, kCommandId));
  rig->add_fault(rule(FaultAction::kDuplicate, kFeedbackBaseId + 4));
  rig->run_until(6000000);
  auto& c = rig->controller();
  char text[256];
  c.describe_fault(text, sizeof text);
  INFO(text);
  REQUIRE(c.fault().reason == ControllerFault::kNone);
  REQUIRE(c.stats().late_feedback > 100);     // the drops happened ...
  REQUIRE(c.stats().repeated_frames > 5000);  // ... and the repeats were seen and ignored
  REQUIRE(rig->servo(0).stats().commands_repeated > 5000);
  REQUIRE(max_error(*rig) < 0.005);
  REQUIRE(rig->monitor().violations() == 0);
}

TEST_CASE("missing feedback of one node beyond the timeout: stale feedback") {
  auto rig = make_rig(attractor());
  rig->add_fault(rule(FaultAction::kDrop, kFeedbackBaseId + 3, 0x7FF, 1000000));
  rig->run_until(3000000);
  // The last fresh sample answers the SYNC at 0.999 s; timeout 3 ms: detected at the first
  // compute point after 1.002 s.
  require_safe_stop(*rig, ControllerFault::kStaleFeedback, 3, 1002000, 1003000);
}

TEST_CASE("feedback delayed beyond the timeout: stale feedback") {
  auto rig = make_rig(attractor());
  FaultRule delay = rule(FaultAction::kDelay, kFeedbackBaseId + 1, 0x7FF, 800000);
  delay.delay_us = 5000;
  rig->add_fault(delay);
  rig->run_until(3000000);
  require_safe_stop(*rig, ControllerFault::kStaleFeedback, 1, 802000, 803000);
}

TEST_CASE("a corrupted feedback frame: checksum error") {
  auto rig = make_rig(attractor());
  FaultRule corrupt = rule(FaultAction::kCorrupt, kFeedbackBaseId + 4, 0x7FF, 1200000, 1201000);
  corrupt.byte_index = 5;
  corrupt.xor_mask = 0x10;
  rig->add_fault(corrupt);
  rig->run_until(3000000);
  require_safe_stop(*rig, ControllerFault::kChecksumError, 4, 1200000, 1201000);
}

TEST_CASE("a corrupted command frame: the servos reject it and report, the controller stops") {
  auto rig = make_rig(attractor());
  FaultRule corrupt = rule(FaultAction::kCorrupt, kCommandId, 0x7FF, 1000000, 1001000);
  corrupt.byte_index = 3;
  rig->add_fault(corrupt);
  rig->run_until(3000000);
  require_safe_stop(*rig, ControllerFault::kChecksumError, -1, 1000000, 1002000);
  for (int j = 0; j < katana::kJoints; ++j) REQUIRE(rig->servo(j).stats().bad_frames == 1);
}

TEST_CASE("a node that goes silent: stale feedback first, then it is also silent") {
  auto rig = make_rig(attractor());
  // Everything node 5 sends: FEEDBACK 0x185, HEARTBEAT 0x705, FAULT 0x085 (low 3 bits = node).
  rig->add_fault(rule(FaultAction::kDrop, 0x005, 0x00F, 1500000));
  rig->run_until(3000000);
  require_safe_stop(*rig, ControllerFault::kStaleFeedback, 5, 1502000, 1503000);
  REQUIRE(rig->controller().stats().faults_after_first > 0);
}

TEST_CASE("lost heartbeats only: silent node") {
  auto rig = make_rig(attractor());
  rig->add_fault(rule(FaultAction::kDrop, kHeartbeatBaseId + 2, 0x7FF, 1000000));
  rig->run_until(3000000);
  // Heartbeat every 100 ms, timeout 350 ms: detected 350..451 ms after the last one.
  require_safe_stop(*rig, ControllerFault::kSilentNode, 2, 1250000, 1451000);
}

TEST_CASE("a node that never answers: startup timeout, nothing enabled") {
  auto rig = make_rig(attractor());
  rig->add_fault(rule(FaultAction::kDrop, 0x006, 0x00F));
  rig->run_until(1500000);
  auto& c = rig->controller();
  REQUIRE(c.fault().reason == ControllerFault::kStartupTimeout);
  REQUIRE(c.fault().node == 6);
  REQUIRE(c.state() == ControllerState::kStopped);
  REQUIRE(rig->monitor().commands() == 0);
  for (int j = 0; j < katana::kJoints; ++j)
    REQUIRE(rig->servo(j).state() == NodeState::kPreOperational);
}

TEST_CASE("bus errors: an error frame destroying a frame, and bus-off") {
  SECTION("error frame") {
    auto rig = make_rig(attractor());
    rig->add_fault(rule(FaultAction::kErrorFrame, kFeedbackBaseId + 1, 0x7FF, 2000000, 2001000));
    rig->run_until(4000000);
    require_safe_stop(*rig, ControllerFault::kBusError, 0, 2000000, 2001000);
  }
  SECTION("bus-off") {
    auto rig = make_rig(attractor());
    rig->add_fault(rule(FaultAction::kBusOff, 0, 0, 1700000));
    rig->run_until(4000000);
    require_safe_stop(*rig, ControllerFault::kBusError, 0, 1700000, 1700100);
  }
}

TEST_CASE("NaN from the dynamical system: controlled stop") {
  CorruptibleAttractor model;
  auto rig = make_rig(model.view());
  rig->run_until(4000000, [&](std::uint64_t t) {
    if (t == 1000000) model.a[3 * katana::kJoints + 3] = std::numeric_limits<double>::quiet_NaN();
  });
  require_safe_stop(*rig, ControllerFault::kNonFinite, 0, 1000000, 1001000);
}

TEST_CASE("a DS that drives a joint into its limit: stopped at the margin, never beyond") {
  double target[katana::kJoints];
  for (int j = 0; j < katana::kJoints; ++j) target[j] = kTarget[j];
  target[2] = 3.5;  // beyond the elbow's 2.3 rad
  auto rig = make_rig(attractor(target, 3.0));
  double max_reference = -1e9;
  rig->run_until(4000000, [&](std::uint64_t) {
    max_reference = std::fmax(max_reference, rig->controller().reference_rad(2));
  });
  require_safe_stop(*rig, ControllerFault::kSetpointBeyondLimit, 3, 100000, 2000000);
  REQUIRE(max_reference <= katana::kMaxAngleRad[2] - 0.02 + 1e-12);
}

TEST_CASE("commands lost: the servo watchdogs trip and the controller stops on their faults") {
  auto rig = make_rig(attractor());
  rig->add_fault(rule(FaultAction::kDrop, kCommandId, 0x7FF, 1000000));
  rig->run_until(3000000);
  require_safe_stop(*rig, ControllerFault::kServoFault, -1, 1020000, 1023000);
  for (int j = 0; j < katana::kJoints; ++j) {
    REQUIRE(rig->servo(j).state() == NodeState::kFault);
    REQUIRE(rig->servo(j).fault() == ServoFault::kWatchdog);
  }
}

TEST_CASE("a push into a hard stop: the controller stops, the servo faults at the stop") {
  auto rig = make_rig(attractor());
  // The gripper forced open against its 1 N m servo: 3 N m for 0.4 s drive it into its stop.
  // The DS, restarted from the pushed joint, would set a point beyond the limit margin first.
  rig->add_push(5, ExternalPush{1000000, 0.0, 3.0, 400000});
  rig->run_until(3000000);
  require_safe_stop(*rig, ControllerFault::kSetpointBeyondLimit, 6, 1000000, 1200000);
  REQUIRE(rig->servo(5).fault() == ServoFault::kJointLimit);
  REQUIRE(rig->controller().stats().faults_after_first > 0);  // the servo's FAULT came too
}

TEST_CASE("feedback that jumps farther than the joint can move: implausible feedback") {
  // Node 2's reported position is off by 0.2 rad from 1 s on (a glitch behind the checksum);
  // the bound is 4 x 2 rad/s over one period plus the 3 ms feedback timeout: 0.032 rad.
  auto rig = make_rig(attractor());
  rig->set_feedback_glitch(1, FeedbackGlitch{1000000, 0.2, 0});
  rig->run_until(3000000);
  require_safe_stop(*rig, ControllerFault::kImplausibleFeedback, 2, 1000000, 1001000);
  REQUIRE(rig->controller().fault().detail == kImplausibleJump);
  char text[256];
  rig->controller().describe_fault(text, sizeof text);
  REQUIRE(std::string(text).find("jumped farther than the joint can move") != std::string::npos);
}

TEST_CASE("feedback outside the joint range: implausible feedback") {
  // Node 3 (elbow, range +-2.3 rad) reports 2 rad more than it is at from 1.5 s on: beyond
  // the range by more than 0.1 rad.
  auto rig = make_rig(attractor());
  rig->set_feedback_glitch(2, FeedbackGlitch{1500000, 2.0, 0});
  rig->run_until(3500000);
  require_safe_stop(*rig, ControllerFault::kImplausibleFeedback, 3, 1500000, 1501000);
  REQUIRE(rig->controller().fault().detail == kImplausibleOutOfRange);
}

TEST_CASE("an instantaneous displacement is implausible, the same push over 50 ms is not") {
  SECTION("teleported") {
    auto rig = make_rig(attractor());
    rig->add_push(0, ExternalPush{1200000, 0.15, 0.0, 0});
    rig->run_until(3000000);
    require_safe_stop(*rig, ControllerFault::kImplausibleFeedback, 1, 1200000, 1201000);
    REQUIRE(rig->controller().fault().detail == kImplausibleJump);
  }
  SECTION("dragged over 50 ms (peak 4.7 rad/s)") {
    auto rig = make_rig(attractor());
    rig->add_push(0, ExternalPush{1200000, 0.15, 0.0, 50000});
    rig->run_until(6000000);
    REQUIRE(rig->controller().fault().reason == ControllerFault::kNone);
    REQUIRE(rig->controller().stats().resyncs >= 1);
    REQUIRE(max_error(*rig) < 0.005);
  }
}

TEST_CASE("a small feedback offset within the plausible motion is not a fault") {
  // 0.01 rad: below the jump bound and the resync threshold; the loop settles 0.01 rad off on
  // that joint (the controller only knows the reported angle) and nothing trips.
  auto rig = make_rig(attractor());
  rig->set_feedback_glitch(1, FeedbackGlitch{1000000, 0.01, 0});
  rig->run_until(6000000);
  REQUIRE(rig->controller().fault().reason == ControllerFault::kNone);
  REQUIRE(rig->monitor().violations() == 0);
}
