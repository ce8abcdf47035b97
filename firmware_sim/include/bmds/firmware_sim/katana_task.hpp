// The Katana obstacle task of the paper's first experiment, rebuilt: carry an object from
// different start poses to one target while passing over a box on the table. Demonstrations
// are generated (Cartesian waypoints around the box + closed-form IK + human-like variation)
// in joint space, the space the BM model is trained in.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bmds/firmware_sim/box_obstacle.hpp"
#include "bmds/firmware_sim/katana_arm.hpp"

namespace bmds::fw::katana {

struct Task {
  BoxObstacle box{Eigen::Vector3d(0.20, -0.07, 0.0), Eigen::Vector3d(0.34, 0.07, 0.16)};
  Eigen::Vector3d target_m{0.26, -0.24, 0.10};  ///< tool centre point at the goal
  double target_pitch_rad = 2.6;                ///< tool pointing down and forward
  double target_roll_rad = 0.3;                 ///< joint 5 at the goal
  double target_gripper_rad = 0.5;              ///< joint 6 at the goal (object held)
  double demo_clearance_m = 0.04;               ///< every demo keeps the arm this far from the box
};

/// The joint-space goal: IK of the target (elbow-up branch) plus joints 5 and 6.
/// Real-time safe: yes.
std::array<double, kJoints> target_joints(const Task& task) noexcept;

/// Smallest distance of the arm's links (shoulder-elbow, elbow-wrist, wrist-tool) to the box.
/// Real-time safe: yes.
double clearance_m(const Task& task, const double* q) noexcept;

struct Demo {
  std::vector<double> t_s;
  std::vector<std::array<double, kJoints>> q_rad, v_rad_s;
  double min_clearance_m = 0.0;
  double max_speed_rad_s = 0.0;
};

/// `count` demonstrations from different start poses, sampled every `dt_s`, seeded. Each
/// starts and ends at rest, ends exactly at target_joints(), stays within the joint limits and
/// keeps demo_clearance_m from the box (draws that do not are redrawn). Real-time safe: no.
std::vector<Demo> generate_demos(const Task& task, int count, std::uint64_t seed, double dt_s);

/// The project's CSV demonstration format: header `demo,t,x1..x6,v1..v6`, one row per sample.
/// Real-time safe: no.
std::string demos_to_csv(const std::vector<Demo>& demos);

}  // namespace bmds::fw::katana
