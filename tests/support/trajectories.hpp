// An independent convergence check for tests: explicit Euler through the runtime evaluator on a
// model file's packed view (original coordinates), from given starts.
#pragma once

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/runtime/evaluate.hpp"

namespace bmds::test {

struct Rollouts {
  int starts = 0;
  int converged = 0;
  std::vector<Eigen::VectorXd> failed;
};

/// Euler with dt below the stability bound of A^1 (and at most dt_max_s), for at most
/// max_time_s; converged when |xi - target| < radius.
inline Rollouts rollouts(const model::ModelFile& model, const std::vector<Eigen::VectorXd>& starts,
                         double radius, double dt_max_s, double max_time_s) {
  const model::PackedModel packed = model::pack_model(model);
  const model::PackedView view = packed.view();
  const Eigen::VectorXcd lambda =
      Eigen::EigenSolver<Eigen::MatrixXd>(model.gaussians.front().A, false).eigenvalues();
  double dt = dt_max_s;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    dt = std::min(dt, std::abs(lambda[i].real()) / std::norm(lambda[i]));
  }
  Rollouts out;
  out.starts = static_cast<int>(starts.size());
  const long steps = static_cast<long>(max_time_s / dt);
  for (const Eigen::VectorXd& start : starts) {
    model::PackedState x = start;
    bool ok = false;
    for (long s = 0; s < steps; ++s) {
      if ((x - model.target).norm() < radius) {
        ok = true;
        break;
      }
      const auto ev = evaluate(view, x);
      if (ev.status != Status::kOk) break;
      x += dt * ev.velocity;
    }
    if (ok) {
      ++out.converged;
    } else {
      out.failed.push_back(start);
    }
  }
  return out;
}

/// A grid of n x n starts over the box [lo, hi] (2-D).
inline std::vector<Eigen::VectorXd> grid_starts(const Eigen::Vector2d& lo,
                                                const Eigen::Vector2d& hi, int n) {
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd x(2);
      x << lo[0] + (hi[0] - lo[0]) * i / (n - 1), lo[1] + (hi[1] - lo[1]) * j / (n - 1);
      out.push_back(x);
    }
  }
  return out;
}

}  // namespace bmds::test
