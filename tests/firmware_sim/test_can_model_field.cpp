// The controller steps its model through the runtime: with a generated float header (the
// committed chain_d6_k15_float.hpp, d = 6, K = 15) driving the Katana cell on the virtual bus,
// every cycle's reference is bmds::integrate_step of the previous one, bit for bit, in float
// (the arithmetic the cross-target tests compare), and the arm reaches the model's target.
// Control: the same model stepped in double (chain_d6_k15_double.hpp) and rounded to float, what
// a controller that computed in double would command, does not match those bits.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"
#include "katana_rig_fixture.hpp"

using namespace bmds::fw;
using namespace bmds::fw::test;

namespace {

constexpr int kD = katana::kJoints;
static_assert(chain6f::kDim == kD, "a 6-D model for the 6 joints");

// The Katana configuration with the first two joints limited to 0.25 rad/s, so that the model
// (which moves them faster) runs into the limit and the runtime's scaling is compared too.
ControllerConfig<kD> slow_config() {
  ControllerConfig<kD> config = controller_config(katana::kArm);
  config.velocity_limit_rad_s[0] = config.velocity_limit_rad_s[1] = 0.25;
  return config;
}

// The joints' velocity limits as the controller hands them to the runtime.
template <typename Scalar>
bmds::AxisRateLimits<Scalar, kD> joint_limits() {
  const ControllerConfig<kD> config = slow_config();
  bmds::AxisRateLimits<Scalar, kD> limits;
  for (int j = 0; j < kD; ++j)
    limits.max_rate_per_s[j] = static_cast<Scalar>(config.velocity_limit_rad_s[j]);
  return limits;
}

}  // namespace

TEST_CASE("every cycle's reference is the runtime's float step of the previous one") {
  double start[kD], target[kD];
  const int last = chain6f::kNumGaussians - 1;
  for (int j = 0; j < kD; ++j) {  // from the start Gaussian G^K's mean
    target[j] = static_cast<double>(chain6f::kTarget[j]);
    start[j] = static_cast<double>(chain6f::kTarget[j] + chain6f::kMuX[last * kD + j]);
  }
  ServoParams servos[kD];
  for (int j = 0; j < kD; ++j) servos[j] = servo_params(katana::kArm, j + 1, start[j]);
  auto rig = std::make_unique<VirtualRig<kD, chain6f::View>>(RigOptions{}, servos, slow_config(),
                                                             chain6f::kModel);
  auto& c = rig->controller();
  const auto limits = joint_limits<float>();
  const auto double_limits = joint_limits<double>();
  const float dt_s = 1000.0f * 1e-6f;  // the period in float, as the controller forms it
  chain6f::State before = c.reference();
  std::uint64_t cycles = c.stats().cycles, resyncs = c.stats().resyncs;
  int compared = 0, mismatches = 0, double_mismatches = 0, limited = 0, regions_seen = 0;
  bool seen[chain6f::kNumGaussians + 1] = {};
  rig->run_until(12000000, [&](std::uint64_t) {
    if (c.stats().cycles == cycles) return;
    cycles = c.stats().cycles;
    const chain6f::State after = c.reference();
    // Cycles that followed the model (not the start-up, not a resync to the measured joints).
    if (c.state() == ControllerState::kRunning && c.stats().resyncs == resyncs &&
        c.stats().commands_sent > 0 && !(after == before)) {
      const auto step = bmds::integrate_step(chain6f::kModel, before, dt_s, limits);
      if (std::memcmp(step.next.data(), after.data(), sizeof(float) * kD) != 0) ++mismatches;
      const auto in_double =
          bmds::integrate_step(chain6::kModel, before.cast<double>().eval(), 1e-3, double_limits);
      if (!(in_double.next.cast<float>().eval() == after)) ++double_mismatches;
      if (step.speed_limited) ++limited;
      const int region = step.evaluation.region;
      if (!seen[region]) ++regions_seen;
      seen[region] = true;
      ++compared;
    }
    resyncs = c.stats().resyncs;
    before = after;
  });
  char text[256];
  c.describe_fault(text, sizeof text);
  INFO(text << "; " << compared << " cycles compared, " << regions_seen << " regions");
  REQUIRE(c.fault().reason == ControllerFault::kNone);
  CHECK(compared > 5000);
  CHECK(mismatches == 0);
  CHECK(double_mismatches > 0);  // control
  CHECK(limited > 1000);         // the joint velocity limits were active on the way
  CHECK(regions_seen >= 10);     // the motion crossed most of the chain's regions
  CHECK(max_error(*rig, target) < 0.005);
  CHECK(rig->monitor().violations() == 0);
  WARN(compared << " cycles compared bit for bit, " << limited << " speed-limited, " << regions_seen
                << " regions; stepping in double would differ in " << double_mismatches);
}
