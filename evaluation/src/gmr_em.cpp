#include "bmds/evaluation/gmr_em.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "bmds/runtime/evaluate.hpp"

namespace bmds::evaluation {
namespace {

// k-means++ (Arthur & Vassilvitskii 2007): each next centre drawn with probability
// proportional to the squared distance to the nearest centre chosen so far.
std::vector<Eigen::VectorXd> kmeans_pp(const Eigen::MatrixXd& data, int k, std::mt19937_64& rng) {
  const Eigen::Index n = data.cols();
  std::vector<Eigen::VectorXd> centres;
  std::uniform_int_distribution<Eigen::Index> pick(0, n - 1);
  centres.push_back(data.col(pick(rng)));
  Eigen::VectorXd d2 = (data.colwise() - centres[0]).colwise().squaredNorm().transpose();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (static_cast<int>(centres.size()) < k) {
    const double total = d2.sum();
    Eigen::Index chosen = n - 1;
    if (total > 0.0) {
      double u = unit(rng) * total;
      for (Eigen::Index i = 0; i < n; ++i) {
        u -= d2[i];
        if (u <= 0.0) {
          chosen = i;
          break;
        }
      }
    } else {
      chosen = pick(rng);
    }
    centres.push_back(data.col(chosen));
    d2 = d2.cwiseMin((data.colwise() - centres.back()).colwise().squaredNorm().transpose());
  }
  return centres;
}

}  // namespace

JointGmm fit_gmm_em(const Eigen::MatrixXd& data, const GmrEmOptions& options) {
  const int k_count = options.num_gaussians;
  const Eigen::Index n = data.cols(), dd = data.rows();
  if (k_count < 1 || n < k_count) throw std::invalid_argument("GMM-EM: need at least K samples");
  std::mt19937_64 rng(options.seed);
  const Eigen::VectorXd mean = data.rowwise().mean();
  const Eigen::VectorXd var =
      (data.colwise() - mean).array().square().rowwise().mean().matrix().cwiseMax(1e-300);
  const Eigen::MatrixXd reg = (options.regularization * var).asDiagonal();

  // Initialization: k-means++ centres, a few Lloyd steps, then moments of the clusters.
  std::vector<Eigen::VectorXd> centres = kmeans_pp(data, k_count, rng);
  std::vector<int> label(static_cast<size_t>(n), 0);
  for (int it = 0; it < 10; ++it) {
    for (Eigen::Index i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (int k = 0; k < k_count; ++k) {
        const double d2 = (data.col(i) - centres[static_cast<size_t>(k)]).squaredNorm();
        if (d2 < best) {
          best = d2;
          label[static_cast<size_t>(i)] = k;
        }
      }
    }
    for (int k = 0; k < k_count; ++k) {
      Eigen::VectorXd sum = Eigen::VectorXd::Zero(dd);
      int count = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        if (label[static_cast<size_t>(i)] == k) {
          sum += data.col(i);
          ++count;
        }
      }
      if (count > 0) centres[static_cast<size_t>(k)] = sum / count;
    }
  }
  Eigen::MatrixXd resp = Eigen::MatrixXd::Zero(k_count, n);  // responsibilities
  for (Eigen::Index i = 0; i < n; ++i) resp(label[static_cast<size_t>(i)], i) = 1.0;

  JointGmm gmm;
  gmm.priors.assign(static_cast<size_t>(k_count), 0.0);
  gmm.means.assign(static_cast<size_t>(k_count), Eigen::VectorXd::Zero(dd));
  gmm.covariances.assign(static_cast<size_t>(k_count), Eigen::MatrixXd::Identity(dd, dd));
  double previous = -std::numeric_limits<double>::infinity();
  for (int it = 0; it < options.max_iterations; ++it) {
    // M-step (first from the k-means labels).
    for (int k = 0; k < k_count; ++k) {
      const size_t uk = static_cast<size_t>(k);
      const double nk = resp.row(k).sum();
      if (nk < 1e-10) {  // an empty component: re-seed it at a random sample, broad
        gmm.priors[uk] = 1.0 / static_cast<double>(n);
        gmm.means[uk] = data.col(std::uniform_int_distribution<Eigen::Index>(0, n - 1)(rng));
        gmm.covariances[uk] = Eigen::MatrixXd(var.asDiagonal());
        continue;
      }
      gmm.priors[uk] = nk / static_cast<double>(n);
      gmm.means[uk] = data * resp.row(k).transpose() / nk;
      const Eigen::MatrixXd centred = data.colwise() - gmm.means[uk];
      gmm.covariances[uk] = centred * resp.row(k).asDiagonal() * centred.transpose() / nk + reg;
    }
    // E-step with log-sum-exp; log N for all samples of a component at once through L^-1.
    Eigen::MatrixXd logp(k_count, n);
    for (int k = 0; k < k_count; ++k) {
      const size_t uk = static_cast<size_t>(k);
      const Eigen::LLT<Eigen::MatrixXd> llt(gmm.covariances[uk]);
      const Eigen::MatrixXd lower = llt.matrixL();
      double log_det = 0.0;
      for (Eigen::Index i = 0; i < dd; ++i) log_det += std::log(lower(i, i));
      const Eigen::MatrixXd y =
          lower.triangularView<Eigen::Lower>().solve(data.colwise() - gmm.means[uk]);
      logp.row(k) =
          (std::log(gmm.priors[uk]) - 0.5 * static_cast<double>(dd) * std::log(2.0 * M_PI) -
           log_det - 0.5 * y.colwise().squaredNorm().array())
              .matrix();
    }
    double total = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double top = logp.col(i).maxCoeff();
      const double lse = top + std::log((logp.col(i).array() - top).exp().sum());
      resp.col(i) = (logp.col(i).array() - lse).exp().matrix();
      total += lse;
    }
    gmm.mean_log_likelihood = total / static_cast<double>(n);
    gmm.iterations = it + 1;
    if (gmm.mean_log_likelihood - previous < options.tolerance) break;
    previous = gmm.mean_log_likelihood;
  }
  return gmm;
}

GmrEm::GmrEm(const trainer::Demonstrations& demos, const Eigen::VectorXd& target,
             const GmrEmOptions& options) {
  if (demos.empty()) throw std::invalid_argument("GMR-EM: no demonstrations");
  dim_ = static_cast<int>(target.size());
  Eigen::Index total = 0;
  for (const auto& demo : demos) total += demo.pos.cols();
  Eigen::MatrixXd data(2 * dim_, total);
  Eigen::Index at = 0;
  for (const auto& demo : demos) {
    if (demo.vel.cols() != demo.pos.cols()) throw std::invalid_argument("GMR-EM: demo needs vel");
    data.block(0, at, dim_, demo.pos.cols()) = demo.pos.colwise() - target;
    data.block(dim_, at, dim_, demo.pos.cols()) = demo.vel;
    at += demo.pos.cols();
  }
  gmm_ = fit_gmm_em(data, options);
  // Pack as the runtime's view: A^k = Svx Sxx^-1, B^k = mu_v - A^k mu_x (Eq. 7).
  std::vector<model::GaussianRecord> records;
  for (size_t k = 0; k < gmm_.priors.size(); ++k) {
    model::GaussianRecord g;
    g.mu = gmm_.means[k];
    g.sigma = gmm_.covariances[k];
    const Eigen::MatrixXd sxx = g.sigma.topLeftCorner(dim_, dim_);
    const Eigen::MatrixXd svx = g.sigma.bottomLeftCorner(dim_, dim_);
    g.A = sxx.llt().solve(svx.transpose()).transpose();
    g.B = g.mu.tail(dim_) - g.A * g.mu.head(dim_);
    g.v = Eigen::VectorXd::Unit(dim_, 0);  // unused by Eq. 7
    records.push_back(g);
  }
  packed_ = model::pack_model(target, records, 1.0);
  // Eq. 7 weighs N^k with the prior pi^k: fold log pi^k into the log-normalizer.
  for (size_t k = 0; k < gmm_.priors.size(); ++k) packed_.log_norm[k] += std::log(gmm_.priors[k]);
}

int GmrEm::num_parameters() const {
  const int dd = 2 * dim_;
  const int k = size();
  return k * (dd + dd * (dd + 1) / 2) + (k - 1);
}

Eigen::VectorXd GmrEm::velocity(const Eigen::VectorXd& xi) const {
  StateVector<double, Eigen::Dynamic> state(dim_);
  for (int i = 0; i < dim_; ++i) state[i] = xi[i];
  const auto eval = evaluate_gmr(packed_.view(), state);
  Eigen::VectorXd out(dim_);
  for (int i = 0; i < dim_; ++i) out[i] = eval.velocity[i];
  return out;
}

}  // namespace bmds::evaluation
