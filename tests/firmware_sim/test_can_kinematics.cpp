// Kinematics of the Katana-like and Hoap-3-like arms: known poses, FK(IK(p)) = p.
#include <catch2/catch.hpp>

#include "bmds/firmware_sim/box_obstacle.hpp"
#include "bmds/firmware_sim/hoap3_arm.hpp"
#include "bmds/firmware_sim/katana_arm.hpp"
#include "bmds/runtime/random.hpp"

using namespace bmds::fw;

TEST_CASE("Katana: straight up at zero") {
  const double q[6] = {0, 0, 0, 0, 0, 0};
  const auto p = katana::forward(q);
  REQUIRE(p.tool.x() == Approx(0.0).margin(1e-12));
  REQUIRE(p.tool.z() == Approx(katana::kShoulderHeightM + katana::kUpperArmM + katana::kForearmM +
                               katana::kToolM));
  const double q2[6] = {1.5707963267948966, 1.5707963267948966, 0, 0, 0, 0};  // horizontal, +y
  const auto p2 = katana::forward(q2);
  REQUIRE(p2.tool.y() == Approx(katana::kUpperArmM + katana::kForearmM + katana::kToolM));
  REQUIRE(p2.tool.z() == Approx(katana::kShoulderHeightM));
}

TEST_CASE("Katana: inverse kinematics inverts forward kinematics") {
  const std::uint64_t seed = 11;
  INFO("seed " << seed);
  bmds::Random<bmds::SplitMix64> rng(seed);
  int solved = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(0.0, 0.4));
    const double pitch = rng.uniform(1.6, 3.0);
    double q[6] = {0, 0, 0, 0, 0.1, 0.2};
    if (!katana::inverse(p, pitch, 1, q)) continue;
    ++solved;
    const auto fk = katana::forward(q);
    REQUIRE((fk.tool - p).norm() < 1e-9);
    REQUIRE(q[1] + q[2] + q[3] == Approx(pitch));
  }
  REQUIRE(solved > 500);
  REQUIRE_FALSE([] {
    double q[6];
    return katana::inverse(Eigen::Vector3d(2.0, 0.0, 0.2), 2.0, 1, q);
  }());
}

TEST_CASE("Hoap-3: forward kinematics and DLS inverse kinematics") {
  const double zero[4] = {0, 0, 0, 0};
  REQUIRE(hoap3::forward(zero).pen.z() == Approx(-(hoap3::kUpperArmM + hoap3::kForearmM)));
  const std::uint64_t seed = 12;
  INFO("seed " << seed);
  bmds::Random<bmds::SplitMix64> rng(seed);
  for (int i = 0; i < 100; ++i) {
    double q_true[4];
    for (int j = 0; j < 4; ++j)
      q_true[j] = rng.uniform(hoap3::kMinAngleRad[j] + 0.4, hoap3::kMaxAngleRad[j] - 0.4);
    q_true[3] = rng.uniform(0.4, 2.0);  // away from the straight-arm singularity
    const Eigen::Vector3d target = hoap3::forward(q_true).pen;
    double q[4] = {q_true[0] + 0.2, q_true[1] - 0.1, q_true[2] + 0.1, q_true[3] - 0.2};
    REQUIRE(hoap3::inverse(target, q) < 1e-6);
  }
}

TEST_CASE("box obstacle distances") {
  const BoxObstacle box{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)};
  REQUIRE(box.distance(Eigen::Vector3d(0.5, 0.5, 0.5)) == 0.0);
  REQUIRE(box.distance(Eigen::Vector3d(2, 0.5, 0.5)) == Approx(1.0));
  REQUIRE(box.distance(Eigen::Vector3d(2, 2, 0.5)) == Approx(std::sqrt(2.0)));
  REQUIRE(box.distance(Eigen::Vector3d(-1, 0.5, 2), Eigen::Vector3d(2, 0.5, 2)) == Approx(1.0));
}
