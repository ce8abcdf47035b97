#include "bmds/trainer/mixture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bmds/model/mixture_density.hpp"

namespace bmds::trainer {

Mixture assemble(std::vector<model::GaussianRecord> gaussians, double alpha,
                 DensityTable& training) {
  Mixture m;
  m.gaussians = std::move(gaussians);
  // delta is not known before the densities: pack with a placeholder, then set it.
  m.packed =
      model::pack_model(Eigen::VectorXd::Zero(m.gaussians.front().B.size()), m.gaussians, 1.0);
  const auto columns = training.columns(m.gaussians, m.packed);
  const int num_k = m.size();
  std::vector<double> log_n(static_cast<size_t>(num_k));
  double min_log_p = std::numeric_limits<double>::infinity();
  for (Eigen::Index p = 0; p < training.size(); ++p) {
    gather(columns, p, log_n.data());
    min_log_p = std::min(min_log_p, model::log_mixture_density(log_n.data(), num_k));
  }
  // In log space: delta itself may be tiny in high dimensions.
  const double log_delta = std::log(alpha) + min_log_p;
  m.delta = std::exp(log_delta);
  m.packed.log_delta_k = log_delta + std::log(static_cast<double>(num_k));
  return m;
}

}  // namespace bmds::trainer
