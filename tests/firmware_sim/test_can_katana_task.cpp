// The generated Katana obstacle-task demonstrations: different starts, one exact goal, at rest
// at both ends, within the limits, clear of the box; deterministic per seed; CSV header.
#include <catch2/catch.hpp>
#include <set>

#include "bmds/firmware_sim/katana_task.hpp"

using namespace bmds::fw;

TEST_CASE("Katana demos reach one goal around the box") {
  const katana::Task task;
  const std::uint64_t seed = 1;
  INFO("seed " << seed);
  const auto demos = katana::generate_demos(task, 5, seed, 0.01);
  REQUIRE(demos.size() == 5);
  const auto goal = katana::target_joints(task);
  REQUIRE(katana::within_limits(goal.data()));
  REQUIRE((katana::forward(goal.data()).tool - task.target_m).norm() < 1e-12);
  std::set<double> starts;
  for (const auto& d : demos) {
    REQUIRE(d.q_rad.size() == d.t_s.size());
    REQUIRE(d.t_s.size() > 300);
    REQUIRE(d.q_rad.back() == goal);  // bit-exact common end point
    for (int j = 0; j < katana::kJoints; ++j) {
      REQUIRE(d.v_rad_s.front()[static_cast<std::size_t>(j)] == 0.0);
      REQUIRE(d.v_rad_s.back()[static_cast<std::size_t>(j)] == 0.0);
    }
    REQUIRE(d.min_clearance_m >= task.demo_clearance_m);
    for (const auto& q : d.q_rad) {
      REQUIRE(katana::within_limits(q.data()));
      REQUIRE(katana::clearance_m(task, q.data()) >= task.demo_clearance_m);
    }
    // The path really goes over the box: the tool passes above its top near y = 0.
    bool over = false;
    for (const auto& q : d.q_rad) {
      const auto p = katana::forward(q.data()).tool;
      if (std::abs(p.y()) < 0.02 && p.z() > task.box.max_m.z() + 0.05) over = true;
    }
    REQUIRE(over);
    starts.insert(d.q_rad.front()[0]);
    for (std::size_t i = 1; i < d.t_s.size(); ++i) REQUIRE(d.t_s[i] > d.t_s[i - 1]);
  }
  REQUIRE(starts.size() == 5);  // five different start poses
  const auto again = katana::generate_demos(task, 5, seed, 0.01);
  REQUIRE(katana::demos_to_csv(again) == katana::demos_to_csv(demos));
  REQUIRE(katana::demos_to_csv(katana::generate_demos(task, 5, 2, 0.01)) !=
          katana::demos_to_csv(demos));
  const std::string csv = katana::demos_to_csv(demos);
  REQUIRE(csv.rfind("demo,t,x1,x2,x3,x4,x5,x6,v1,v2,v3,v4,v5,v6\n", 0) == 0);
}
