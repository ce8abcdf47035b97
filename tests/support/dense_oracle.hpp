// A deliberately simple evaluation of Eq. 10 straight from the model file: dense Eigen
// matrices, explicit inverse and determinant per call, linear-space densities where they
// cannot underflow. No precomputation shared with the runtime, so the two can check each other.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "bmds/model/model_file.hpp"

namespace bmds::test {

struct OracleResult {
  Eigen::VectorXd velocity;
  int region = 0;  ///< 1..K in Omega^k; 0 outside D
  bool in_domain = false;
  // Distances to the decision boundaries (for the boundary band of the comparison):
  double nearest_gap = 0;       ///< log N_(nearest) - log N_(second nearest)
  double domain_gap = 0;        ///< log p - log delta
  double plane_gap = 0;         ///< v^j . (x - mu^j) / (|x| + |mu^j|) for the nearest j > 1
  double plane_value = 0;       ///< v^j . (x - mu^j) itself (0 when j = 1: no plane decides)
  double term_scale = 0;        ///< max_k |A^k x| + |B^k|: the magnitude of the blended terms
  int nearest = 0, second = 0;  ///< 0-based: the nearest and the second nearest Gaussian
  double h_lo = 1;              ///< the pair's weight of G^k in Omega^k, k < K
};

/// Eq. 10 at xi (original coordinates), by the book.
inline OracleResult oracle_evaluate(const model::ModelFile& model, const Eigen::VectorXd& xi) {
  const int d = model.dim;
  const int num_k = static_cast<int>(model.gaussians.size());
  const Eigen::VectorXd x = xi - model.target;
  OracleResult r;
  r.velocity = Eigen::VectorXd::Zero(d);
  std::vector<double> log_n(static_cast<std::size_t>(num_k));
  for (int k = 0; k < num_k; ++k) {
    const auto& g = model.gaussians[static_cast<std::size_t>(k)];
    const Eigen::MatrixXd sxx = g.sigma.topLeftCorner(d, d);
    const Eigen::VectorXd diff = x - g.mu.head(d);
    const double quad = diff.dot(sxx.inverse() * diff);
    log_n[static_cast<std::size_t>(k)] =
        -0.5 * quad - 0.5 * std::log(std::pow(2 * M_PI, d) * sxx.determinant());
    const auto& a = g.A;
    r.term_scale = std::max(r.term_scale, (a * x).norm() + g.B.norm());
  }
  int nearest = 0;
  for (int k = 1; k < num_k; ++k) {
    if (log_n[static_cast<std::size_t>(k)] > log_n[static_cast<std::size_t>(nearest)]) nearest = k;
  }
  double second = -HUGE_VAL;
  r.nearest = nearest;
  r.second = nearest;
  for (int k = 0; k < num_k; ++k) {
    if (k != nearest && log_n[static_cast<std::size_t>(k)] > second) {
      second = log_n[static_cast<std::size_t>(k)];
      r.second = k;
    }
  }
  const double log_max = log_n[static_cast<std::size_t>(nearest)];
  r.nearest_gap = log_max - second;
  // p = (1/K) sum_k N_k (Eq. 4), in linear space when the largest density cannot underflow.
  double log_p;
  if (log_max > -700) {
    double p = 0;
    for (double l : log_n) p += std::exp(l);
    log_p = std::log(p / num_k);
  } else {
    double sum = 0;
    for (double l : log_n) sum += std::exp(l - log_max);
    log_p = log_max + std::log(sum / num_k);
  }
  r.domain_gap = log_p - std::log(model.delta);
  r.in_domain = log_p >= std::log(model.delta);
  if (!r.in_domain) {
    r.velocity = model.gaussians[0].A * x;
    r.region = 0;
    return r;
  }
  int region = nearest;
  if (nearest > 0) {
    const auto& g = model.gaussians[static_cast<std::size_t>(nearest)];
    const double along = g.v.dot(x - g.mu.head(d));
    r.plane_value = along;
    r.plane_gap = along / (x.norm() + g.mu.head(d).norm());
    if (along > 0) region = nearest - 1;
  } else {
    r.plane_gap = HUGE_VAL;
  }
  r.region = region + 1;
  const auto& lo = model.gaussians[static_cast<std::size_t>(region)];
  if (region == num_k - 1) {
    r.velocity = lo.A * x + lo.B;
    return r;
  }
  const auto& hi = model.gaussians[static_cast<std::size_t>(region + 1)];
  // The pair's weights (Eq. 7 over two), h_lo = N_lo / (N_lo + N_hi), linear where safe.
  const double l_lo = log_n[static_cast<std::size_t>(region)];
  const double l_hi = log_n[static_cast<std::size_t>(region + 1)];
  double h_lo;
  if (std::max(l_lo, l_hi) > -700 && std::min(l_lo, l_hi) > -700) {
    h_lo = std::exp(l_lo) / (std::exp(l_lo) + std::exp(l_hi));
  } else {
    h_lo = 1.0 / (1.0 + std::exp(l_hi - l_lo));
  }
  r.h_lo = h_lo;
  r.velocity = h_lo * (lo.A * x + lo.B) + (1.0 - h_lo) * (hi.A * x + hi.B);
  return r;
}

}  // namespace bmds::test
