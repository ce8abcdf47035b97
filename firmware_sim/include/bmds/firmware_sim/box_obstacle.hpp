// An axis-aligned box obstacle and distances to it (for the Katana obstacle task).
#pragma once

#include <Eigen/Core>

namespace bmds::fw {

struct BoxObstacle {
  Eigen::Vector3d min_m;
  Eigen::Vector3d max_m;
  /// Euclidean distance of a point to the box (0 inside). Real-time safe: yes.
  double distance(const Eigen::Vector3d& p) const noexcept {
    const Eigen::Vector3d d = (min_m - p).cwiseMax(p - max_m).cwiseMax(0.0);
    return d.norm();
  }
  /// Smallest distance of the segment a-b to the box, sampled every 5 mm. Real-time safe: yes.
  double distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const noexcept {
    const int steps = 1 + static_cast<int>((b - a).norm() / 0.005);
    double best = distance(a);
    for (int i = 1; i <= steps; ++i) {
      const double d = distance(a + (b - a) * (static_cast<double>(i) / steps));
      best = d < best ? d : best;
    }
    return best;
  }
};

}  // namespace bmds::fw
