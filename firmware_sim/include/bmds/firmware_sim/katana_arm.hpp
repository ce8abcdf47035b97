// A Katana-like 6-joint arm (after the Neuronics Katana 6M180 used in the paper's obstacle
// experiment): joint ranges, servo limits, link lengths, forward kinematics and a closed-form
// position IK. docs/firmware-sim.md has the figure of the conventions.
//
// Joints: 1 base yaw (about z), 2 shoulder pitch, 3 elbow pitch, 4 wrist pitch (angles in the
// arm's vertical plane, measured from the vertical, positive leaning away from the base),
// 5 wrist roll and 6 gripper (neither moves the tool centre point).
// Lengths [m]: shoulder height 0.2015, upper arm 0.190, forearm 0.139, wrist to tool centre
// point 0.1473 (the 6M180's published link lengths).
#pragma once

#include <Eigen/Core>

namespace bmds::fw::katana {

inline constexpr int kJoints = 6;
inline constexpr double kShoulderHeightM = 0.2015;
inline constexpr double kUpperArmM = 0.190;
inline constexpr double kForearmM = 0.139;
inline constexpr double kToolM = 0.1473;

inline constexpr double kMinAngleRad[kJoints] = {-3.0, -0.6, -2.3, -2.1, -2.9, -0.8};
inline constexpr double kMaxAngleRad[kJoints] = {3.0, 2.2, 2.3, 2.1, 2.9, 1.2};
inline constexpr double kVelocityLimitRadS[kJoints] = {2.0, 2.0, 2.0, 2.5, 3.0, 3.0};
inline constexpr double kStopDecelerationRadS2[kJoints] = {4.0, 4.0, 4.0, 6.0, 8.0, 8.0};

/// Points along the arm for joint angles q: shoulder, elbow, wrist, tool centre point.
struct ArmPoints {
  Eigen::Vector3d shoulder, elbow, wrist, tool;
};

/// Forward kinematics. Real-time safe: yes.
ArmPoints forward(const double* q) noexcept;

/// Joints 1-4 that put the tool centre point at `tool_m` with the tool pointing at
/// `tool_pitch_rad` from the vertical (q2 + q3 + q4), elbow on the `elbow_sign` side (+1: q3 > 0).
/// False when out of reach. Real-time safe: yes.
bool inverse(const Eigen::Vector3d& tool_m, double tool_pitch_rad, int elbow_sign,
             double* q_out) noexcept;

/// True when every joint is within its range. Real-time safe: yes.
bool within_limits(const double* q) noexcept;

}  // namespace bmds::fw::katana
