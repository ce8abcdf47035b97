// log N_k at a fixed set of points, memoized per Gaussian.
//
// A Gaussian is determined by its aligned sample range (the fit is deterministic), so a
// merge only adds one new column; every other column is reused bit for bit. The values are
// computed by the runtime's own log_density, so cached and fresh evaluations are identical.
#pragma once

#include <Eigen/Core>
#include <map>
#include <utility>
#include <vector>

#include "bmds/model/packed_model.hpp"

namespace bmds::trainer {

class DensityTable {
 public:
  explicit DensityTable(Eigen::MatrixXd points) : points_(std::move(points)) {}

  /// Drops the cached column of the Gaussian fitted on these samples (its fit changed).
  void forget(int first_sample, int last_sample) { cache_.erase({first_sample, last_sample}); }

  const Eigen::MatrixXd& points() const { return points_; }  ///< d x P, target-centred
  Eigen::Index size() const { return points_.cols(); }

  /// Columns of log N_k for every Gaussian of `model` (ranges identify them).
  std::vector<const Eigen::VectorXd*> columns(const std::vector<model::GaussianRecord>& gaussians,
                                              const model::PackedModel& packed);

 private:
  Eigen::MatrixXd points_;
  std::map<std::pair<int, int>, Eigen::VectorXd> cache_;
};

/// Gathers log N_k(point p) for all k into `out` (size K).
inline void gather(const std::vector<const Eigen::VectorXd*>& columns, Eigen::Index p,
                   double* out) {
  for (size_t k = 0; k < columns.size(); ++k) out[k] = (*columns[k])[p];
}

}  // namespace bmds::trainer
