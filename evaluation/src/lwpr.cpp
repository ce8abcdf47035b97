#include "bmds/evaluation/lwpr.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace bmds::evaluation {

LwprRegressor::LwprRegressor(int input_dim, const Eigen::MatrixXd& distance_metric,
                             const LwprOptions& options)
    : n_(input_dim), d_(distance_metric), options_(options) {}

double LwprRegressor::activation(const ReceptiveField& rf, const Eigen::VectorXd& x) const {
  const Eigen::VectorXd diff = x - rf.centre;
  return std::exp(-0.5 * diff.dot(d_ * diff));  // Gaussian kernel of Eq. (2005, 3)
}

void LwprRegressor::update(const Eigen::VectorXd& x, double y) {
  double best = 0.0;
  for (ReceptiveField& rf : rfs_) {
    const double w = activation(rf, x);
    best = std::max(best, w);
    if (w < options_.w_cutoff) continue;
    const double lambda = rf.lambda;
    // Incremental weighted means of input and output (2005, Table 1, step 2a).
    const double sum_new = lambda * rf.sum_w + w;
    rf.x0 = (lambda * rf.sum_w * rf.x0 + w * x) / sum_new;
    rf.beta0 = (lambda * rf.sum_w * rf.beta0 + w * y) / sum_new;
    rf.sum_w = sum_new;
    // Incremental PLS, one projection after the other on the deflated input (step 2b).
    Eigen::VectorXd z = x - rf.x0;
    double res = y - rf.beta0;
    for (size_t r = 0; r < rf.u.size(); ++r) {
      rf.u[r] = lambda * rf.u[r] + w * z * res;
      const double norm = rf.u[r].norm();
      const double s = norm > 0.0 ? z.dot(rf.u[r]) / norm : 0.0;
      rf.ss[r] = lambda * rf.ss[r] + w * s * s;
      rf.sr[r] = lambda * rf.sr[r] + w * s * res;
      rf.sz[r] = lambda * rf.sz[r] + w * z * s;
      rf.beta[r] = rf.sr[r] / rf.ss[r];
      rf.p[r] = rf.sz[r] / rf.ss[r];
      z -= s * rf.p[r];
      res -= s * rf.beta[r];
    }
    rf.lambda =
        options_.tau_lambda * rf.lambda + options_.final_lambda * (1.0 - options_.tau_lambda);
  }
  if (best < options_.w_gen) {  // nothing covers x well enough: a new RF centred on it
    ReceptiveField rf;
    rf.centre = x;
    rf.x0 = x;
    rf.beta0 = y;
    rf.sum_w = 1.0;
    rf.lambda = options_.init_lambda;
    for (int r = 0; r < n_; ++r) {
      rf.u.push_back(1e-6 * Eigen::VectorXd::Unit(n_, r));  // a tiny seed direction
      rf.p.push_back(Eigen::VectorXd::Zero(n_));
      rf.sz.push_back(Eigen::VectorXd::Zero(n_));
      rf.beta.push_back(0.0);
      rf.ss.push_back(1e-10);
      rf.sr.push_back(0.0);
    }
    rfs_.push_back(std::move(rf));
  }
}

double LwprRegressor::predict(const Eigen::VectorXd& x) const {
  double sum_w = 0.0, sum_wy = 0.0;
  for (const ReceptiveField& rf : rfs_) {
    const double w = activation(rf, x);
    if (w < options_.w_cutoff) continue;
    Eigen::VectorXd z = x - rf.x0;
    double y = rf.beta0;
    for (size_t r = 0; r < rf.u.size(); ++r) {
      const double norm = rf.u[r].norm();
      const double s = norm > 0.0 ? z.dot(rf.u[r]) / norm : 0.0;
      y += rf.beta[r] * s;
      z -= s * rf.p[r];
    }
    sum_w += w;
    sum_wy += w * y;
  }
  return sum_w > 0.0 ? sum_wy / sum_w : 0.0;
}

int LwprRegressor::num_parameters() const {
  const int per_rf = n_ + n_ + 1 + n_ * (2 * n_ + 1);
  return num_receptive_fields() * per_rf + n_ * (n_ + 1) / 2;
}

Lwpr::Lwpr(const trainer::Demonstrations& demos, const LwprOptions& options) {
  if (demos.empty()) throw std::invalid_argument("LWPR: no demonstrations");
  dim_ = static_cast<int>(demos[0].pos.rows());
  Eigen::Index total = 0;
  for (const auto& demo : demos) total += demo.pos.cols();
  Eigen::MatrixXd xs(dim_, total), ys(dim_, total);
  Eigen::Index at = 0;
  for (const auto& demo : demos) {
    if (demo.vel.cols() != demo.pos.cols()) throw std::invalid_argument("LWPR: demo needs vel");
    xs.middleCols(at, demo.pos.cols()) = demo.pos;
    ys.middleCols(at, demo.pos.cols()) = demo.vel;
    at += demo.pos.cols();
  }
  const double diag = (xs.rowwise().maxCoeff() - xs.rowwise().minCoeff()).norm();
  const double sigma = std::max(options.width_rel * diag, 1e-12);
  const Eigen::MatrixXd metric = Eigen::MatrixXd::Identity(dim_, dim_) / (sigma * sigma);
  for (int i = 0; i < dim_; ++i) outputs_.emplace_back(dim_, metric, options);
  std::vector<Eigen::Index> order(static_cast<size_t>(total));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::mt19937_64 rng(options.seed);
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    for (Eigen::Index idx : order) {
      for (int i = 0; i < dim_; ++i) {
        outputs_[static_cast<size_t>(i)].update(xs.col(idx), ys(i, idx));
      }
    }
  }
}

int Lwpr::num_parameters() const {
  int n = 0;
  for (const auto& r : outputs_) n += r.num_parameters();
  return n;
}

int Lwpr::size() const {
  return outputs_.empty() ? 0 : outputs_[0].num_receptive_fields();
}

Eigen::VectorXd Lwpr::velocity(const Eigen::VectorXd& xi) const {
  Eigen::VectorXd out(dim_);
  for (int i = 0; i < dim_; ++i) out[i] = outputs_[static_cast<size_t>(i)].predict(xi);
  return out;
}

}  // namespace bmds::evaluation
