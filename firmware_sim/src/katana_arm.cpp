#include "bmds/firmware_sim/katana_arm.hpp"

#include <cmath>

namespace bmds::fw::katana {

ArmPoints forward(const double* q) noexcept {
  // In the arm's vertical plane: r (horizontal, away from the base) and z; an angle theta from
  // the vertical points along (sin theta, cos theta).
  const double a2 = q[1], a3 = q[1] + q[2], a4 = q[1] + q[2] + q[3];
  const double r_elbow = kUpperArmM * std::sin(a2);
  const double z_elbow = kShoulderHeightM + kUpperArmM * std::cos(a2);
  const double r_wrist = r_elbow + kForearmM * std::sin(a3);
  const double z_wrist = z_elbow + kForearmM * std::cos(a3);
  const double r_tool = r_wrist + kToolM * std::sin(a4);
  const double z_tool = z_wrist + kToolM * std::cos(a4);
  const double c = std::cos(q[0]), s = std::sin(q[0]);
  ArmPoints p;
  p.shoulder = Eigen::Vector3d(0.0, 0.0, kShoulderHeightM);
  p.elbow = Eigen::Vector3d(c * r_elbow, s * r_elbow, z_elbow);
  p.wrist = Eigen::Vector3d(c * r_wrist, s * r_wrist, z_wrist);
  p.tool = Eigen::Vector3d(c * r_tool, s * r_tool, z_tool);
  return p;
}

bool inverse(const Eigen::Vector3d& tool_m, double tool_pitch_rad, int elbow_sign,
             double* q_out) noexcept {
  const double yaw = std::atan2(tool_m.y(), tool_m.x());
  const double r = std::hypot(tool_m.x(), tool_m.y());
  // Wrist point, then the planar two-link problem shoulder -> wrist.
  const double rw = r - kToolM * std::sin(tool_pitch_rad);
  const double zw = tool_m.z() - kShoulderHeightM - kToolM * std::cos(tool_pitch_rad);
  const double cos3 = (rw * rw + zw * zw - kUpperArmM * kUpperArmM - kForearmM * kForearmM) /
                      (2.0 * kUpperArmM * kForearmM);
  if (cos3 < -1.0 || cos3 > 1.0) return false;
  const double q3 = (elbow_sign >= 0 ? 1.0 : -1.0) * std::acos(cos3);
  // Angles from the vertical: the wrist lies at atan2(rw, zw); the forearm bends it by q3.
  const double q2 = std::atan2(rw, zw) -
                    std::atan2(kForearmM * std::sin(q3), kUpperArmM + kForearmM * std::cos(q3));
  q_out[0] = yaw;
  q_out[1] = q2;
  q_out[2] = q3;
  q_out[3] = tool_pitch_rad - q2 - q3;
  return true;
}

bool within_limits(const double* q) noexcept {
  for (int j = 0; j < kJoints; ++j)
    if (!(q[j] >= kMinAngleRad[j] && q[j] <= kMaxAngleRad[j])) return false;
  return true;
}

}  // namespace bmds::fw::katana
