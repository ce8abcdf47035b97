// Detecting demonstrations that follow different patterns (LASA's Multi_Models shapes): BM's
// single time-indexed chain of Gaussians can represent only one.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "bmds/trainer/training_data.hpp"

namespace bmds::trainer {

/// Similarity of two demos: the mean over aligned indices of the cosine between their
/// velocities (1 = same direction everywhere).
Eigen::MatrixXd direction_similarity(const AlignedDemos& aligned);

/// Groups of demos (0-based) linked by a similarity of at least `threshold` (single linkage).
std::vector<std::vector<int>> pattern_groups(const Eigen::MatrixXd& similarity, double threshold);

}  // namespace bmds::trainer
