// A Hoap-3-like 4-DOF arm (the Fujitsu humanoid of the paper's drawing experiment): shoulder
// pitch (about y), shoulder roll (about x), upper-arm yaw (about the upper arm), elbow pitch.
// Lengths [m] (ours, Hoap-3-sized): upper arm 0.110, forearm to pen tip 0.135; the shoulder is
// the origin, the arm hangs along -z at q = 0.
#pragma once

#include <Eigen/Core>

namespace bmds::fw::hoap3 {

inline constexpr int kJoints = 4;
inline constexpr double kUpperArmM = 0.110;
inline constexpr double kForearmM = 0.135;
inline constexpr double kMinAngleRad[kJoints] = {-3.1, -1.6, -1.6, 0.0};
inline constexpr double kMaxAngleRad[kJoints] = {3.1, 0.3, 1.6, 2.3};

struct ArmPoints {
  Eigen::Vector3d shoulder, elbow, pen;
};

/// Forward kinematics. Real-time safe: yes.
ArmPoints forward(const double* q) noexcept;

/// Damped least-squares position IK from `q` (in: the start, out: the solution), respecting
/// the joint ranges. Returns the final position error [m]. Real-time safe: yes.
double inverse(const Eigen::Vector3d& pen_m, double* q, int iterations = 200) noexcept;

}  // namespace bmds::fw::hoap3
