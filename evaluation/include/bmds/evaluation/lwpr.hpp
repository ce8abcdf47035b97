// LWPR baseline of Table I: locally weighted projection regression (Vijayakumar & Schaal 2000;
// Vijayakumar, D'Souza & Schaal, Neural Computation 17, 2005), learning xi_dot = f(xi) with
// one incremental regressor per output dimension. Implemented from the published update
// equations (2005, Table 1: incremental PLS per receptive field). Deviations, documented in
// docs/metrics.md: the distance metric D stays at its initial value (no gradient adaptation of
// D), and every RF uses all n PLS projections from the start (n = d inputs).
#pragma once

#include <cstdint>
#include <vector>

#include "bmds/evaluation/motion_model.hpp"

namespace bmds::evaluation {

struct LwprOptions {
  double width_rel = 0.06;     ///< RF width sigma as a fraction of the input box diagonal:
                               ///< D = I / sigma^2
  double w_gen = 0.2;          ///< add an RF when no RF is activated more than this
  double w_cutoff = 1e-3;      ///< RFs activated less than this are neither updated nor used
  double init_lambda = 0.999;  ///< forgetting factor, annealed towards final_lambda
  double final_lambda = 0.99999;
  double tau_lambda = 0.9999;
  int epochs = 8;          ///< passes over the shuffled training data
  std::uint64_t seed = 1;  ///< shuffling seed
};

/// One receptive field of a scalar-output LWPR.
struct ReceptiveField {
  Eigen::VectorXd centre;
  double sum_w = 0.0;                     ///< W, the forgotten sum of activations
  Eigen::VectorXd x0;                     ///< weighted input mean
  double beta0 = 0.0;                     ///< weighted output mean
  std::vector<Eigen::VectorXd> u, p, sz;  ///< projection directions, regressions on z, SZ stats
  std::vector<double> beta, ss, sr;       ///< output regressions, SS and SR statistics
  double lambda = 0.999;
};

/// Incremental LWPR with a scalar output.
class LwprRegressor {
 public:
  LwprRegressor(int input_dim, const Eigen::MatrixXd& distance_metric, const LwprOptions& options);
  /// One incremental update with (x, y) (2005, Table 1); adds an RF on demand.
  void update(const Eigen::VectorXd& x, double y);
  /// sum_k w_k y_k / sum_k w_k; 0 where no RF is active (no data nearby).
  double predict(const Eigen::VectorXd& x) const;
  int num_receptive_fields() const { return static_cast<int>(rfs_.size()); }
  /// Numbers needed for a prediction: per RF centre, x0, beta0 and the n projections (u, p,
  /// beta), plus the shared distance metric.
  int num_parameters() const;

 private:
  double activation(const ReceptiveField& rf, const Eigen::VectorXd& x) const;
  int n_;
  Eigen::MatrixXd d_;
  LwprOptions options_;
  std::vector<ReceptiveField> rfs_;
};

class Lwpr final : public MotionModel {
 public:
  /// Trains on all samples (pos -> vel) of `demos`.
  Lwpr(const trainer::Demonstrations& demos, const LwprOptions& options);
  std::string name() const override { return "LWPR"; }
  int dim() const override { return dim_; }
  int num_parameters() const override;
  /// Receptive fields per output dimension (the same inputs create the same RFs in every one).
  int size() const override;
  Eigen::VectorXd velocity(const Eigen::VectorXd& xi) const override;
  const std::vector<LwprRegressor>& regressors() const { return outputs_; }

 private:
  int dim_ = 0;
  std::vector<LwprRegressor> outputs_;
};

}  // namespace bmds::evaluation
