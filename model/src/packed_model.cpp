#include "bmds/model/packed_model.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bmds::model {

PackedView PackedModel::view() const {
  return PackedView{dim,
                    num_gaussians,
                    target.data(),
                    mu_x.data(),
                    inv_chol.data(),
                    log_norm.data(),
                    A.data(),
                    B.data(),
                    normal.data(),
                    log_delta_k,
                    parent.data(),
                    first_child.data(),
                    next_sibling.data(),
                    field.smooth ? FieldForm::kSmooth : FieldForm::kPaper,
                    field.band_width,
                    plane_slope.data(),
                    field.speed_cap,
                    lyapunov.empty() ? nullptr : lyapunov.data(),
                    field.descent_rate,
                    field.descent_radius};
}

std::vector<int> PackedModel::children(int k) const {
  std::vector<int> out;
  for (int c = first_child[static_cast<size_t>(k)]; c >= 0;
       c = next_sibling[static_cast<size_t>(c)])
    out.push_back(c);
  return out;
}

namespace {

// parent[k] < k for every k >= 1 and parent[0] = -1: a tree rooted at G^1 whose Gaussians are
// numbered from the target outwards; children and siblings in increasing index order.
void pack_tree(const std::vector<int>& parents, int num_k, PackedModel& p) {
  p.parent.resize(static_cast<size_t>(num_k));
  for (int k = 0; k < num_k; ++k) {
    const int up = parents.empty() ? k - 1 : parents[static_cast<size_t>(k)];
    if ((k == 0 && up != -1) || (k > 0 && (up < 0 || up >= k))) {
      throw std::invalid_argument("Gaussian " + std::to_string(k + 1) + ": parent " +
                                  std::to_string(up + 1) +
                                  " does not form a tree rooted at G^1 (need 1 <= parent < k)");
    }
    p.parent[static_cast<size_t>(k)] = up;
  }
  p.first_child.assign(static_cast<size_t>(num_k), -1);
  p.next_sibling.assign(static_cast<size_t>(num_k), -1);
  for (int k = num_k - 1; k >= 1; --k) {  // prepend in decreasing order: lists end up sorted
    const size_t up = static_cast<size_t>(p.parent[static_cast<size_t>(k)]);
    p.next_sibling[static_cast<size_t>(k)] = p.first_child[up];
    p.first_child[up] = k;
  }
}

}  // namespace

void pack_gaussian(const GaussianRecord& g, int k, PackedModel& p) {
  const int d = p.dim;
  if (g.mu.size() != 2 * d || g.sigma.rows() != 2 * d || g.sigma.cols() != 2 * d ||
      g.A.rows() != d || g.A.cols() != d || g.B.size() != d || g.v.size() != d) {
    throw std::invalid_argument("Gaussian " + std::to_string(k + 1) + ": inconsistent shapes");
  }
  const Eigen::MatrixXd sxx = g.sigma.topLeftCorner(d, d);
  Eigen::LLT<Eigen::MatrixXd> llt(sxx);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("Gaussian " + std::to_string(k + 1) +
                                ": position covariance Sxx is not positive definite");
  }
  const Eigen::MatrixXd lower = llt.matrixL();
  const Eigen::MatrixXd inv =
      lower.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(d, d));
  double log_det_l = 0.0;
  for (int i = 0; i < d; ++i) log_det_l += std::log(lower(i, i));
  p.log_norm[k] = -0.5 * d * std::log(2.0 * M_PI) - log_det_l;
  // The plane blend rises over 2 x `plane_softness` standard deviations of Sxx^k along v^k,
  // starting at Phi^k (runtime: past_plane).
  const double std_along = std::sqrt(g.v.dot(sxx * g.v));
  p.plane_slope[static_cast<size_t>(k)] =
      p.field.plane_softness > 0.0 ? 1.0 / (p.field.plane_softness * std_along) : 0.0;
  for (int i = 0; i < d; ++i) {
    p.mu_x[k * d + i] = g.mu[i];
    p.B[k * d + i] = g.B[i];
    p.normal[k * d + i] = g.v[i];
    for (int j = 0; j < d; ++j) {
      p.inv_chol[(k * d + i) * d + j] = j <= i ? inv(i, j) : 0.0;
      p.A[(k * d + i) * d + j] = g.A(i, j);
    }
  }
}

PackedModel pack_model(const Eigen::VectorXd& target, const std::vector<GaussianRecord>& gaussians,
                       double delta, const FieldSpec& field, const std::vector<int>& parents) {
  const int d = static_cast<int>(target.size());
  const int num_k = static_cast<int>(gaussians.size());
  if (num_k < 1 || num_k > kPackedMaxK) {
    throw std::invalid_argument("a model needs 1 to " + std::to_string(kPackedMaxK) +
                                " Gaussians, got " + std::to_string(num_k));
  }
  if (!(delta > 0.0) || !std::isfinite(delta)) {
    throw std::invalid_argument("the domain threshold delta must be positive and finite");
  }
  if (!parents.empty() && parents.size() != gaussians.size()) {
    throw std::invalid_argument("the tree names " + std::to_string(parents.size()) +
                                " parents for " + std::to_string(num_k) + " Gaussians");
  }
  if (!(field.band_width >= 0.0) || !(field.plane_softness >= 0.0) || !(field.speed_cap >= 0.0) ||
      !std::isfinite(field.band_width) || !std::isfinite(field.plane_softness) ||
      !std::isfinite(field.speed_cap)) {
    throw std::invalid_argument(
        "the field's band width, plane softness and speed cap must be "
        "finite and >= 0");
  }
  const Eigen::MatrixXd& P = field.lyapunov;
  if (P.size() > 0 &&
      (!field.smooth || P.rows() != d || P.cols() != d || !P.allFinite() ||
       !(field.descent_rate > 0.0) || !(field.descent_radius > 0.0) ||
       !std::isfinite(field.descent_rate) || !std::isfinite(field.descent_radius))) {
    throw std::invalid_argument(
        "the field's Lyapunov function needs a smooth field, a finite d x d P and a positive "
        "descent rate and radius");
  }
  PackedModel p;
  p.dim = d;
  p.num_gaussians = num_k;
  p.field = field;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index j = 0; j < P.cols(); ++j) p.lyapunov.push_back(P(i, j));
  p.plane_slope.resize(static_cast<size_t>(num_k));
  pack_tree(parents, num_k, p);
  p.target.assign(target.data(), target.data() + d);
  p.mu_x.resize(static_cast<size_t>(num_k * d));
  p.inv_chol.resize(static_cast<size_t>(num_k * d * d));
  p.log_norm.resize(static_cast<size_t>(num_k));
  p.A.resize(static_cast<size_t>(num_k * d * d));
  p.B.resize(static_cast<size_t>(num_k * d));
  p.normal.resize(static_cast<size_t>(num_k * d));
  for (int k = 0; k < num_k; ++k) pack_gaussian(gaussians[static_cast<size_t>(k)], k, p);
  p.log_delta_k = std::log(delta) + std::log(static_cast<double>(num_k));
  return p;
}

PackedModel pack_model(const ModelFile& model) {
  return pack_model(model.target, model.gaussians, model.delta, model.field, model.parents);
}

}  // namespace bmds::model
