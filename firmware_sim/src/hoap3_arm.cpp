#include "bmds/firmware_sim/hoap3_arm.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>

namespace bmds::fw::hoap3 {

ArmPoints forward(const double* q) noexcept {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  const Eigen::Matrix3d shoulder =
      (AngleAxisd(q[0], Vector3d::UnitY()) * AngleAxisd(q[1], Vector3d::UnitX()) *
       AngleAxisd(q[2], Vector3d::UnitZ()))
          .toRotationMatrix();
  const Eigen::Matrix3d elbow = shoulder * AngleAxisd(q[3], Vector3d::UnitY()).toRotationMatrix();
  ArmPoints p;
  p.shoulder = Vector3d::Zero();
  p.elbow = shoulder * Vector3d(0.0, 0.0, -kUpperArmM);
  p.pen = p.elbow + elbow * Vector3d(0.0, 0.0, -kForearmM);
  return p;
}

double inverse(const Eigen::Vector3d& pen_m, double* q, int iterations) noexcept {
  const double damping = 1e-3;
  double error = 0.0;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Vector3d e = pen_m - forward(q).pen;
    error = e.norm();
    if (error < 1e-9) break;
    Eigen::Matrix<double, 3, kJoints> jac;
    for (int j = 0; j < kJoints; ++j) {  // numerical Jacobian (central differences)
      double qp[kJoints], qm[kJoints];
      std::copy(q, q + kJoints, qp);
      std::copy(q, q + kJoints, qm);
      qp[j] += 1e-6;
      qm[j] -= 1e-6;
      jac.col(j) = (forward(qp).pen - forward(qm).pen) / 2e-6;
    }
    const Eigen::Matrix3d jjt =
        jac * jac.transpose() + damping * damping * Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, kJoints, 1> dq = jac.transpose() * jjt.inverse() * e;
    for (int j = 0; j < kJoints; ++j)
      q[j] = std::min(std::max(q[j] + dq[j], kMinAngleRad[j]), kMaxAngleRad[j]);
  }
  return (pen_m - forward(q).pen).norm();
}

}  // namespace bmds::fw::hoap3
