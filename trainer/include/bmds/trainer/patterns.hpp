// Detecting demonstrations that follow different patterns (LASA's Multi_Models shapes): each
// group gets its own chain of Gaussians (chain_layout.hpp).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "bmds/trainer/training_data.hpp"

namespace bmds::trainer {

/// Similarity of two demos: the mean over aligned indices of the cosine between their
/// velocities (1 = same direction everywhere).
Eigen::MatrixXd direction_similarity(const AlignedDemos& aligned);

/// Groups of demos (0-based) linked by a similarity of at least `threshold` (single linkage).
std::vector<std::vector<int>> pattern_groups(const Eigen::MatrixXd& similarity, double threshold);

/// "{1,2,3} {4,5}": groups of demos as they are numbered (TrainingReport::patterns).
std::string describe_groups(const std::vector<std::vector<int>>& groups);

}  // namespace bmds::trainer
