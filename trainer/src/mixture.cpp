#include "bmds/trainer/mixture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bmds/model/mixture_density.hpp"
#include "bmds/runtime/evaluate.hpp"

namespace bmds::trainer {

namespace {

Eigen::VectorXd velocity_at_target(const Mixture& m) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.packed.dim);
  const auto ev = evaluate_centred(m.view(), zero.data());
  return Eigen::Map<const Eigen::VectorXd>(ev.velocity.data(), m.packed.dim);
}

// Condition (a) for the blended field: at 0 every subregion's dynamics is its Gaussians' B
// (A^k 0 = 0), and only the pairs with G^1 contain B^1, so f(0) = R + c B^1 for a vector R and a
// scalar c > 0 (G^1's weight at its own centre). Two evaluations give both; B^1 = -R / c.
void solve_target_bias(Mixture& m) {
  model::GaussianRecord& g1 = m.gaussians.front();
  const double cap = m.packed.field.speed_cap;
  m.packed.field.speed_cap = 0.0;  // the cap would bend the affine relation
  g1.B.setZero();
  model::pack_gaussian(g1, 0, m.packed);
  const Eigen::VectorXd rest = velocity_at_target(m);
  if (rest.squaredNorm() > 0.0) {
    g1.B = rest;
    model::pack_gaussian(g1, 0, m.packed);
    const double c = (velocity_at_target(m) - rest).dot(rest) / rest.squaredNorm();
    g1.B = -rest / c;
  }
  g1.mu.tail(g1.B.size()) = g1.B;  // mu_v^1 = A^1 mu_x^1 + B^1 = B^1
  model::pack_gaussian(g1, 0, m.packed);
  m.packed.field.speed_cap = cap;
}

}  // namespace

Mixture assemble(std::vector<model::GaussianRecord> gaussians, double alpha, DensityTable& training,
                 const model::FieldSpec& field, std::vector<int> parents) {
  Mixture m;
  m.gaussians = std::move(gaussians);
  m.parents = std::move(parents);
  // delta is not known before the densities: pack with a placeholder, then set it.
  m.packed = model::pack_model(Eigen::VectorXd::Zero(m.gaussians.front().B.size()), m.gaussians,
                               1.0, field, m.parents);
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
  if (field.smooth) solve_target_bias(m);
  return m;
}

}  // namespace bmds::trainer
