// GMR-EM baseline of Table I: a joint GMM over [xi; xi_dot] fitted by EM, evaluated with the
// Gaussian mixture regression of Eq. 7. Not stable by construction (that is the paper's point).
#pragma once

#include <cstdint>
#include <vector>

#include "bmds/evaluation/motion_model.hpp"
#include "bmds/model/packed_model.hpp"

namespace bmds::evaluation {

struct GmrEmOptions {
  int num_gaussians = 8;   ///< K (the benchmark sets it to BM's K for the same motion)
  std::uint64_t seed = 1;  ///< k-means++ seed
  int max_iterations = 300;
  double tolerance = 1e-8;       ///< stop when the mean log-likelihood improves by less
  double regularization = 1e-5;  ///< added to each covariance's diagonal, times the data variance
};

/// The fitted joint Gaussians (in target-centred coordinates) and their priors.
struct JointGmm {
  std::vector<double> priors;
  std::vector<Eigen::VectorXd> means;        ///< 2d each
  std::vector<Eigen::MatrixXd> covariances;  ///< 2d x 2d each
  double mean_log_likelihood = 0.0;
  int iterations = 0;
};

/// EM for a full-covariance GMM on the columns of `data` (D x N), k-means++ initialization.
JointGmm fit_gmm_em(const Eigen::MatrixXd& data, const GmrEmOptions& options);

class GmrEm final : public MotionModel {
 public:
  /// Fits on all samples of `demos` (positions and velocities), the target being `target`.
  GmrEm(const trainer::Demonstrations& demos, const Eigen::VectorXd& target,
        const GmrEmOptions& options);

  std::string name() const override { return "GMR-EM"; }
  int dim() const override { return dim_; }
  int num_parameters() const override;
  int size() const override { return static_cast<int>(gmm_.priors.size()); }
  /// Eq. 7 through the runtime's evaluate_gmr (priors folded into the log-normalizers).
  Eigen::VectorXd velocity(const Eigen::VectorXd& xi) const override;
  const JointGmm& gmm() const { return gmm_; }

 private:
  int dim_ = 0;
  JointGmm gmm_;
  model::PackedModel packed_;
};

}  // namespace bmds::evaluation
