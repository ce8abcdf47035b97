#include "bmds/firmware_sim/hoap3_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "bmds/firmware_sim/hoap3_setup.hpp"
#include "bmds/firmware_sim/joint_demos_csv.hpp"
#include "bmds/runtime/random.hpp"

namespace bmds::fw::hoap3 {

namespace {

/// Minimum-jerk profile 10 s^3 - 15 s^4 + 6 s^5 (Flash & Hogan's model of human reaching).
double min_jerk(double s) {
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

/// The posture the goal is solved from: upper arm forward and down, elbow bent.
constexpr double kGoalSeed[kJoints] = {-0.9, -0.3, 0.0, 0.9};

bool within_limits(const double* q) {
  for (int j = 0; j < kJoints; ++j)
    if (!(q[j] >= kMinAngleRad[j] && q[j] <= kMaxAngleRad[j])) return false;
  return true;
}

}  // namespace

Eigen::Vector2d pen_on_plane(const double* q) noexcept {
  const Eigen::Vector3d pen = forward(q).pen;
  return Eigen::Vector2d(pen.x(), pen.y());
}

double area_margin_m(const DrawingTask& task, const double* q) noexcept {
  const Eigen::Vector2d p = pen_on_plane(q);
  return std::fmin(std::fmin(p.x() - task.area_min_m.x(), task.area_max_m.x() - p.x()),
                   std::fmin(p.y() - task.area_min_m.y(), task.area_max_m.y() - p.y()));
}

double pen_height_m(const DrawingTask& task, const double* q) noexcept {
  return forward(q).pen.z() - task.plane_z_m;
}

std::array<double, kJoints> target_joints(const DrawingTask& task) noexcept {
  std::array<double, kJoints> q{};
  for (int j = 0; j < kJoints; ++j) q[static_cast<std::size_t>(j)] = kGoalSeed[j];
  inverse(Eigen::Vector3d(task.target_m.x(), task.target_m.y(), task.plane_z_m), q.data(), 400);
  return q;
}

std::vector<Demo> generate_demos(const DrawingTask& task, int count, std::uint64_t seed,
                                 double dt_s) {
  if (count < 1 || count > 50) throw std::invalid_argument("demo count must be 1..50");
  if (!(dt_s >= 0.001 && dt_s <= 0.1)) throw std::invalid_argument("dt must be 0.001..0.1 s");
  bmds::Random<bmds::SplitMix64> rng(seed);
  const std::array<double, kJoints> goal = target_joints(task);
  const Eigen::Vector2d lo = task.area_min_m.array() + task.demo_margin_m + 0.005;
  const Eigen::Vector2d hi = task.area_max_m.array() - task.demo_margin_m - 0.005;
  std::vector<Demo> demos;
  int attempts = 0;
  while (static_cast<int>(demos.size()) < count) {
    if (++attempts > 200 * count) throw std::runtime_error("could not draw valid strokes");
    // Starts spread along the far side of the area; each demo a different one.
    const double spread = (static_cast<double>(demos.size()) + rng.uniform()) / count;  // 0..1
    const Eigen::Vector2d start(hi.x() - rng.uniform(0.0, 0.015),
                                lo.y() + (hi.y() - lo.y()) * spread);
    // A curved stroke: quadratic Bezier through a control point beside the straight line (a
    // personal bow of 1-2.5 cm to either side), kept inside the area.
    const Eigen::Vector2d line = task.target_m - start;
    const Eigen::Vector2d normal = Eigen::Vector2d(-line.y(), line.x()).normalized();
    const double bow = (rng.uniform() < 0.5 ? -1.0 : 1.0) * rng.uniform(0.01, 0.025);
    Eigen::Vector2d control = 0.5 * (start + task.target_m) + bow * normal;
    control = control.cwiseMax(lo).cwiseMin(hi);
    // The start posture: the goal posture with a personal upper-arm yaw and shoulder roll,
    // then IK onto the start point.
    std::array<double, kJoints> q0 = goal;
    q0[1] += rng.uniform(-0.15, 0.15);
    q0[2] += rng.uniform(-0.35, 0.35);
    const Eigen::Vector3d start3(start.x(), start.y(), task.plane_z_m);
    if (inverse(start3, q0.data(), 400) > 1e-6) continue;
    const double duration_s = rng.uniform(2.8, 3.6);
    double wobble[2][2];  // smooth in-plane deviations sum_k a_k sin(k pi s), zero at the ends
    for (auto& axis : wobble)
      for (double& a : axis) a = rng.uniform(-0.002, 0.002);

    Demo demo;
    const int samples = static_cast<int>(std::ceil(duration_s / dt_s)) + 1;
    bool ok = true;
    double min_margin = 1e9, max_height = 0.0;
    for (int i = 0; i < samples && ok; ++i) {
      const double s = std::fmin(1.0, i * dt_s / duration_s);
      const double u = min_jerk(s);
      std::array<double, kJoints> q{};
      if (i == samples - 1) {
        q = goal;  // exactly the common target
      } else if (i == 0) {
        q = q0;
      } else {
        Eigen::Vector2d p =
            (1 - u) * (1 - u) * start + 2 * u * (1 - u) * control + u * u * task.target_m;
        for (int a = 0; a < 2; ++a)
          for (int k = 0; k < 2; ++k) p[a] += wobble[a][k] * std::sin((k + 1) * M_PI * s);
        // IK from a reference posture that moves steadily from the start posture to the goal
        // posture: the redundant degree of freedom then travels monotonically too, so the
        // joint velocities point consistently towards the goal (what BM's initial model needs).
        for (int j = 0; j < kJoints; ++j) {
          const auto jj = static_cast<std::size_t>(j);
          q[jj] = q0[jj] + (goal[jj] - q0[jj]) * u;
        }
        if (inverse(Eigen::Vector3d(p.x(), p.y(), task.plane_z_m), q.data(), 200) > 1e-4)
          ok = false;
      }
      if (!within_limits(q.data())) ok = false;
      min_margin = std::fmin(min_margin, area_margin_m(task, q.data()));
      max_height = std::fmax(max_height, std::fabs(pen_height_m(task, q.data())));
      demo.t_s.push_back(i * dt_s);
      demo.q_rad.push_back(q);
    }
    if (!ok || min_margin < task.demo_margin_m) continue;
    demo.min_margin_m = min_margin;
    demo.max_height_m = max_height;
    const std::size_t n = demo.q_rad.size();
    demo.v_rad_s.resize(n);
    bool slow_enough = true;
    for (std::size_t i = 0; i < n; ++i) {
      for (int j = 0; j < kJoints; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        double v = 0.0;  // at rest at both ends
        if (i > 0 && i + 1 < n)
          v = (demo.q_rad[i + 1][jj] - demo.q_rad[i - 1][jj]) / (demo.t_s[i + 1] - demo.t_s[i - 1]);
        demo.v_rad_s[i][jj] = v;
        demo.max_speed_rad_s = std::fmax(demo.max_speed_rad_s, std::fabs(v));
        if (std::fabs(v) > 0.8 * kVelocityLimitRadS[j]) slow_enough = false;
      }
    }
    if (!slow_enough) continue;
    // Consistently towards the goal: the joint-space distance to it never grows.
    bool towards = true;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      double dot = 0.0;
      for (int j = 0; j < kJoints; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        dot += (goal[jj] - demo.q_rad[i][jj]) * demo.v_rad_s[i][jj];
      }
      if (!(dot > 0.0)) towards = false;
    }
    if (!towards) continue;
    demos.push_back(std::move(demo));
  }
  return demos;
}

std::string demos_to_csv(const std::vector<Demo>& demos) {
  return joint_demos_to_csv(demos);
}

}  // namespace bmds::fw::hoap3
