#include "support/fixture_models.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <random>
#include <stdexcept>

namespace bmds::test {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double log_gauss(const VectorXd& x, const VectorXd& mu, const MatrixXd& sxx) {
  Eigen::LLT<MatrixXd> llt(sxx);
  const MatrixXd l = llt.matrixL();
  const VectorXd y = l.triangularView<Eigen::Lower>().solve(x - mu);
  double log_det_l = 0;
  for (Eigen::Index i = 0; i < l.rows(); ++i) log_det_l += std::log(l(i, i));
  return -0.5 * static_cast<double>(x.size()) * std::log(2 * M_PI) - log_det_l -
         0.5 * y.squaredNorm();
}

// Fills sigma, mu, B from mu_x, mu_v, Sxx, A (Eq. 7 backwards: Svx = A Sxx, Svv SPD).
model::GaussianRecord assemble(const VectorXd& mu_x, const VectorXd& mu_v, const MatrixXd& sxx,
                               const MatrixXd& a, double svv_noise) {
  const auto d = mu_x.size();
  model::GaussianRecord g;
  g.mu.resize(2 * d);
  g.mu << mu_x, mu_v;
  const MatrixXd svx = a * sxx;
  g.sigma.resize(2 * d, 2 * d);
  g.sigma << sxx, svx.transpose(), svx,
      a * sxx * a.transpose() + svv_noise * MatrixXd::Identity(d, d);
  g.sigma = 0.5 * (g.sigma + g.sigma.transpose()).eval();
  g.A = a;
  g.B = mu_v - a * mu_x;
  g.v = mu_v.normalized();
  return g;
}

// G^1 at the target, its bias chosen so that the pair (G^1, G^2) blends to 0 at 0 (condition
// (a), docs/interpretation.md): B^1 = mu_v^1 = -(N(0; mu_x^2, Sxx^2) / N(0; 0, Sxx^1)) B^2.
void finish_first(model::ModelFile& model, const MatrixXd& sxx1, const MatrixXd& a1) {
  const int d = model.dim;
  const VectorXd zero = VectorXd::Zero(d);
  if (model.gaussians.size() < 2) {
    model.gaussians.insert(model.gaussians.begin(),
                           assemble(zero, -VectorXd::Unit(d, 0) * 1e-3, sxx1, a1, 1e-4));
    model.gaussians.front().B.setZero();
    return;
  }
  const auto& g2 = model.gaussians.front();
  const MatrixXd sxx2 = g2.sigma.topLeftCorner(d, d);
  const double ratio = std::exp(log_gauss(zero, g2.mu.head(d), sxx2) - log_gauss(zero, zero, sxx1));
  const VectorXd b1 = -ratio * g2.B;
  auto g1 = assemble(zero, b1, sxx1, a1, 1e-4);
  g1.v = -g2.mu.head(d).normalized();  // mu_v^1 ~ 0 in general: the motion direction at G^1
  model.gaussians.insert(model.gaussians.begin(), g1);
}

// delta = alpha * min of p over points along the chain (stand-ins for training points).
void set_domain(model::ModelFile& model, double alpha) {
  const int d = model.dim;
  double min_p = HUGE_VAL;
  for (std::size_t k = 0; k + 1 < model.gaussians.size(); ++k) {
    for (int t = 0; t <= 4; ++t) {
      const VectorXd x =
          model.gaussians[k].mu.head(d) +
          (model.gaussians[k + 1].mu.head(d) - model.gaussians[k].mu.head(d)) * (t / 4.0);
      double p = 0;
      for (const auto& g : model.gaussians) {
        p += std::exp(log_gauss(x, g.mu.head(d), g.sigma.topLeftCorner(d, d)));
      }
      min_p = std::min(min_p, p / static_cast<double>(model.gaussians.size()));
    }
  }
  model.alpha = alpha;
  model.delta = alpha * min_p;
}

}  // namespace

model::ModelFile make_chain_model(int dim, int num_gaussians, std::uint64_t seed) {
  if (dim < 1 || num_gaussians < 2) throw std::invalid_argument("fixture: d >= 1, K >= 2");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(0.8, 1.2);
  model::ModelFile model;
  model.dim = dim;
  model.target = VectorXd::LinSpaced(dim, 0.5, -0.25);
  const double spacing = 0.1, sigma_along = 0.06, sigma_lateral = 0.08;
  // The path: out along e1, bending slowly toward e2 (a bend keeps the planes non-parallel).
  VectorXd position = VectorXd::Zero(dim);
  for (int k = 1; k < num_gaussians; ++k) {
    const double angle = 0.12 * k;
    VectorXd direction = VectorXd::Zero(dim);
    direction[0] = std::cos(angle);
    if (dim > 1) direction[1] = std::sin(angle);
    position += spacing * direction;
    // Frame: along the path and lateral directions.
    MatrixXd frame = MatrixXd::Identity(dim, dim);
    frame.col(0) = direction;
    if (dim > 1) frame.col(1) << -std::sin(angle), std::cos(angle), VectorXd::Zero(dim - 2);
    VectorXd variances = VectorXd::Constant(dim, sigma_lateral * sigma_lateral);
    variances[0] = sigma_along * sigma_along;
    const MatrixXd sxx = frame * variances.asDiagonal() * frame.transpose();
    const double a = 1.0 * jitter(rng), speed = 1.0 * jitter(rng);
    const MatrixXd a_k = -a * MatrixXd::Identity(dim, dim);
    model.gaussians.push_back(assemble(position, -speed * direction, sxx, a_k, 1e-4));
  }
  MatrixXd a1 = -1.5 * MatrixXd::Identity(dim, dim);
  if (dim > 1) {  // a rotational part: the symmetric part stays -1.5 I
    a1(0, 1) = 0.3;
    a1(1, 0) = -0.3;
  }
  finish_first(model, sigma_along * sigma_along * MatrixXd::Identity(dim, dim), a1);
  set_domain(model, 0.5);
  model.parameters = {{"fixture", "chain"}, {"seed", seed}};
  return model;
}

model::ModelFile make_random_model(int dim, int num_gaussians, std::uint64_t seed) {
  if (dim < 1 || num_gaussians < 2) throw std::invalid_argument("fixture: d >= 1, K >= 2");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.3, 1.0);
  const auto random_matrix = [&](int rows, int cols) {
    MatrixXd m(rows, cols);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) m(r, c) = normal(rng);
    }
    return m;
  };
  model::ModelFile model;
  model.dim = dim;
  model.target = random_matrix(dim, 1);
  VectorXd position = VectorXd::Zero(dim);
  for (int k = 1; k < num_gaussians; ++k) {
    position += 0.15 * random_matrix(dim, 1);
    const MatrixXd q = Eigen::HouseholderQR<MatrixXd>(random_matrix(dim, dim)).householderQ();
    VectorXd variances(dim);
    for (int i = 0; i < dim; ++i) variances[i] = std::pow(0.02 + 0.1 * uniform(rng), 2);
    const MatrixXd sxx = q * variances.asDiagonal() * q.transpose();
    const MatrixXd a_k = random_matrix(dim, dim) - 2.0 * MatrixXd::Identity(dim, dim);
    model.gaussians.push_back(assemble(position, random_matrix(dim, 1), sxx, a_k, 1e-3));
  }
  const MatrixXd skew = random_matrix(dim, dim);
  const MatrixXd a1 = 0.5 * (skew - skew.transpose()) - 2.0 * MatrixXd::Identity(dim, dim);
  finish_first(model, 0.003 * MatrixXd::Identity(dim, dim), a1);
  set_domain(model, 0.5);
  model.parameters = {{"fixture", "random"}, {"seed", seed}};
  return model;
}

}  // namespace bmds::test
