// A quadratic Lyapunov function V = xi^T P xi for the smooth field (EXTENSION,
// docs/interpretation.md), learned from the demonstrations: the runtime makes f descend it
// everywhere (descend_lyapunov), which is cheapest where the demonstrations already descend it.
#pragma once

#include <Eigen/Core>

#include "bmds/trainer/training_data.hpp"

namespace bmds::trainer {

/// P, symmetric positive definite with trace d, along which the demonstrations descend as much
/// as they can: it minimizes the mean over the moving samples (speed >= 1% of the peak) of
/// softplus(k c) / k, k = 20, c = xi^T P v / (|xi| |v|) (the cosine between v and -grad V, up
/// to P's scale), by gradient descent on a Cholesky factor from P = I, with a fixed budget.
/// Deterministic. At most 2,000 samples, evenly spread, enter the mean.
Eigen::MatrixXd learn_lyapunov(const PreprocessedDemos& demos);

/// The fraction of the demos' moving samples along which V = xi^T P xi grows (xi^T P v > 0).
double lyapunov_ascent_fraction(const PreprocessedDemos& demos, const Eigen::MatrixXd& P);

}  // namespace bmds::trainer
