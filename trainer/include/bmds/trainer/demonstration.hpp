// Demonstrations as loaded from files, before any preprocessing.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace bmds::trainer {

/// Largest state dimension accepted (the runtime's kMaxDim).
inline constexpr int kMaxInputDim = 12;

/// One demonstration: positions, optional velocities and time stamps, column t = sample t.
struct Demonstration {
  std::string source;    ///< where it came from, for messages: "Angle.mat: demos{3}", "a.csv"
  Eigen::MatrixXd pos;   ///< d x S positions
  Eigen::MatrixXd vel;   ///< d x S velocities, or empty (0 x 0) when the input has none
  Eigen::VectorXd time;  ///< S time stamps [s], strictly increasing
};

using Demonstrations = std::vector<Demonstration>;

}  // namespace bmds::trainer
