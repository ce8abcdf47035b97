// The Hoap-3 drawing scenario: strokes generated on a horizontal surface inside a bounded area
// (hoap3_drawing.hpp), a BM model trained on them in joint space (4-D, `bmds train` defaults),
// run closed loop over the virtual CAN bus with four servo nodes from every demo start and from
// 20 random starts near them. The pen, projected onto the surface, must stay inside the area
// all the time and end within 5 mm of the target; nothing outside the limits, no fault.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "bmds/firmware_sim/hoap3_drawing.hpp"
#include "bmds/firmware_sim/hoap3_setup.hpp"
#include "bmds/firmware_sim/virtual_rig.hpp"
#include "bmds/runtime/random.hpp"
#include "trained_model.hpp"

using namespace bmds::fw;
using Joints = std::array<double, hoap3::kJoints>;

namespace {

constexpr double kToleranceM = 0.005;  // final pen error on the surface
constexpr std::uint64_t kDurationUs = 8000000;
constexpr std::uint64_t kDemoSeed = 1;
constexpr int kDemoCount = 5;

struct Run {
  double final_error_m = 0, min_margin_m = 1e9, max_height_m = 0, settle_s = -1;
  std::uint64_t violations = 0, clamped = 0;
  bool fault = false;
};

template <typename View>
Run run_from(const View& model, const Joints& start, const hoap3::DrawingTask& task) {
  ServoParams servos[hoap3::kJoints];
  for (int j = 0; j < hoap3::kJoints; ++j)
    servos[j] = servo_params(hoap3::kArm, j + 1, start[static_cast<std::size_t>(j)]);
  RigOptions options;
  auto rig = std::make_unique<VirtualRig<hoap3::kJoints, View>>(
      options, servos, controller_config(hoap3::kArm), model);
  Run r;
  rig->run_until(kDurationUs, [&](std::uint64_t t) {
    if (t % 10000 != 0) return;  // sample every 10 ms
    double q[hoap3::kJoints];
    rig->angles(q);
    r.min_margin_m = std::fmin(r.min_margin_m, hoap3::area_margin_m(task, q));
    r.max_height_m = std::fmax(r.max_height_m, std::fabs(hoap3::pen_height_m(task, q)));
    const double error = (hoap3::pen_on_plane(q) - task.target_m).norm();
    if (error > kToleranceM)
      r.settle_s = -1;
    else if (r.settle_s < 0)
      r.settle_s = static_cast<double>(t) * 1e-6;
  });
  double q[hoap3::kJoints];
  rig->angles(q);
  r.final_error_m = (hoap3::pen_on_plane(q) - task.target_m).norm();
  r.violations = rig->monitor().violations();
  r.fault = rig->controller().fault().reason != ControllerFault::kNone;
  for (int j = 0; j < hoap3::kJoints; ++j) r.clamped += rig->servo(j).stats().setpoints_clamped;
  return r;
}

}  // namespace

TEST_CASE("Hoap-3 drawing demos: on the surface, inside the area, one exact goal") {
  const hoap3::DrawingTask task;
  INFO("seed " << kDemoSeed);
  const auto demos = hoap3::generate_demos(task, kDemoCount, kDemoSeed, 0.01);
  REQUIRE(demos.size() == kDemoCount);
  const auto goal = hoap3::target_joints(task);
  REQUIRE((hoap3::pen_on_plane(goal.data()) - task.target_m).norm() < 1e-9);
  REQUIRE(std::fabs(hoap3::pen_height_m(task, goal.data())) < 1e-9);
  for (const auto& d : demos) {
    REQUIRE(d.q_rad.back() == goal);  // bit-exact common end point
    REQUIRE(d.min_margin_m >= task.demo_margin_m);
    REQUIRE(d.max_height_m < 1e-4);
    for (int j = 0; j < hoap3::kJoints; ++j) {
      REQUIRE(d.v_rad_s.front()[static_cast<std::size_t>(j)] == 0.0);
      REQUIRE(d.v_rad_s.back()[static_cast<std::size_t>(j)] == 0.0);
    }
    for (std::size_t i = 0; i < d.q_rad.size(); ++i) {
      REQUIRE(hoap3::area_margin_m(task, d.q_rad[i].data()) >= task.demo_margin_m);
      for (int j = 0; j < hoap3::kJoints; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        REQUIRE(d.q_rad[i][jj] >= hoap3::kMinAngleRad[j]);
        REQUIRE(d.q_rad[i][jj] <= hoap3::kMaxAngleRad[j]);
        if (i > 0) REQUIRE(std::fabs(d.q_rad[i][jj] - d.q_rad[i - 1][jj]) < 0.05);  // continuous
      }
    }
    // Consistently towards the goal (what BM's initial model needs): the joint-space distance
    // to the goal never grows.
    for (std::size_t i = 1; i + 1 < d.q_rad.size(); ++i) {
      double dot = 0.0;
      for (std::size_t j = 0; j < goal.size(); ++j)
        dot += (goal[j] - d.q_rad[i][j]) * d.v_rad_s[i][j];
      REQUIRE(dot > 0.0);
    }
    // A stroke, not a dot: the pen travels at least 4 cm.
    REQUIRE((hoap3::pen_on_plane(d.q_rad.front().data()) - task.target_m).norm() > 0.04);
  }
  REQUIRE(hoap3::demos_to_csv(hoap3::generate_demos(task, kDemoCount, kDemoSeed, 0.01)) ==
          hoap3::demos_to_csv(demos));
  REQUIRE(hoap3::demos_to_csv(demos).rfind("demo,t,x1,x2,x3,x4,v1,v2,v3,v4\n", 0) == 0);
}

TEST_CASE("Hoap-3 drawing: the trained model keeps the pen in the area and ends at the target") {
  const hoap3::DrawingTask task;
  const std::uint64_t start_seed = 1001;
  INFO("demo seed " << kDemoSeed << ", random-start seed " << start_seed);
  const auto demos = hoap3::generate_demos(task, kDemoCount, kDemoSeed, 0.01);
  const auto model =
      test::train_on_csv<hoap3::kJoints>(hoap3::demos_to_csv(demos), "hoap3_drawing_demos.csv");
  const int k = model->view.num_gaussians;
  INFO("trained K = " << k);
  REQUIRE(k >= 2);

  // Starts: every demo's first sample, then 20 within +-0.05 rad of them whose pen starts on
  // the paper (at least 5 mm inside the area).
  std::vector<Joints> starts;
  for (const auto& d : demos) starts.push_back(d.q_rad.front());
  bmds::Random<bmds::SplitMix64> rng(start_seed);
  int drawn = 0;
  while (static_cast<int>(starts.size()) < kDemoCount + 20) {
    Joints q = starts[static_cast<std::size_t>(drawn++ % kDemoCount)];
    for (int j = 0; j < hoap3::kJoints; ++j) {
      double& v = q[static_cast<std::size_t>(j)];
      v = std::fmin(std::fmax(v + rng.uniform(-0.05, 0.05), hoap3::kMinAngleRad[j] + 0.05),
                    hoap3::kMaxAngleRad[j] - 0.05);
    }
    if (hoap3::area_margin_m(task, q.data()) >= 0.005) starts.push_back(q);
    REQUIRE(drawn < 1000);
  }

  double worst_error = 0, worst_margin = 1e9, worst_settle = 0, worst_height = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    INFO("run " << i + 1 << (i < kDemoCount ? " (demo start)" : " (random start)"));
    const Run r = run_from(model->view, starts[i], task);
    INFO("final pen error " << r.final_error_m << " m, area margin " << r.min_margin_m
                            << " m, settled at " << r.settle_s << " s");
    CHECK(r.min_margin_m > 0.0);
    CHECK(r.final_error_m <= kToleranceM);
    CHECK(r.settle_s > 0.0);
    CHECK(r.violations == 0);
    CHECK(r.clamped == 0);
    CHECK_FALSE(r.fault);
    worst_error = std::fmax(worst_error, r.final_error_m);
    worst_margin = std::fmin(worst_margin, r.min_margin_m);
    worst_settle = std::fmax(worst_settle, r.settle_s);
    worst_height = std::fmax(worst_height, r.max_height_m);
  }
  std::printf(
      "hoap3 drawing: K = %d, %zu runs; worst final pen error %.2e m (tolerance %.3f), smallest "
      "area margin %.4f m, latest settling %.2f s, largest pen height off the surface %.4f m\n",
      k, starts.size(), worst_error, kToleranceM, worst_margin, worst_settle, worst_height);
}
