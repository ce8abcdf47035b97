#include "bmds/trainer/gaussian_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bmds::trainer {
namespace {

// The pooled samples of aligned indices [first, last] of `demos` (null: every demo): d x N
// positions and velocities.
void pool(const AlignedDemos& data, int first, int last, const std::vector<int>* demos,
          Eigen::MatrixXd& x, Eigen::MatrixXd& v) {
  const int per = demos ? static_cast<int>(demos->size()) : data.num_demos;
  const int count = (last - first + 1) * per;
  x.resize(data.dim, count);
  v.resize(data.dim, count);
  for (int t = first; t <= last; ++t) {
    const Eigen::MatrixXd& pos = data.pos[static_cast<size_t>(t)];
    const Eigen::MatrixXd& vel = data.vel[static_cast<size_t>(t)];
    if (!demos) {
      x.middleCols((t - first) * per, per) = pos;
      v.middleCols((t - first) * per, per) = vel;
      continue;
    }
    for (int i = 0; i < per; ++i) {
      x.col((t - first) * per + i) = pos.col((*demos)[static_cast<size_t>(i)]);
      v.col((t - first) * per + i) = vel.col((*demos)[static_cast<size_t>(i)]);
    }
  }
}

double rho_x_for(const FitContext& ctx, Eigen::Index count) {
  return count > ctx.data.dim ? ctx.params.rho_x : ctx.params.rho_x_few;
}

Eigen::VectorXd unit_or_axis(const Eigen::VectorXd& v) {
  const double n = v.norm();
  if (n > 0.0) return v / n;
  Eigen::VectorXd e = Eigen::VectorXd::Zero(v.size());
  e[0] = 1.0;
  return e;
}

// log N(x; mu, S) for an SPD S.
double log_gauss(const Eigen::VectorXd& x, const Eigen::VectorXd& mu, const Eigen::MatrixXd& s) {
  Eigen::LLT<Eigen::MatrixXd> llt(s);
  if (llt.info() != Eigen::Success) throw std::runtime_error("covariance is not SPD");
  const Eigen::VectorXd y = llt.matrixL().solve(x - mu);
  double log_det_l = 0.0;
  for (Eigen::Index i = 0; i < s.rows(); ++i) log_det_l += std::log(llt.matrixLLT()(i, i));
  return -0.5 * static_cast<double>(s.rows()) * std::log(2.0 * M_PI) - log_det_l -
         0.5 * y.squaredNorm();
}

}  // namespace

double spectral_radius(const Eigen::MatrixXd& a) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

model::GaussianRecord fit_gaussian(const FitContext& ctx, int first, int last, double rho_x_scale,
                                   const std::vector<int>* demos) {
  const int d = ctx.data.dim;
  Eigen::MatrixXd x, v;
  pool(ctx.data, first, last, demos, x, v);
  const Eigen::Index n = x.cols();
  Eigen::MatrixXd joint(2 * d, n);
  joint << x, v;
  model::GaussianRecord g;
  g.first_sample = first + 1;
  g.last_sample = last + 1;
  g.mu = joint.rowwise().mean();
  const Eigen::MatrixXd centred = joint.colwise() - g.mu;
  g.sigma = centred * centred.transpose() / static_cast<double>(n);  // Eq. 13 (maximum likelihood)
  const double rx = rho_x_scale * rho_x_for(ctx, n) * ctx.diag;
  const double rv = ctx.params.rho_v * ctx.v_max;
  g.sigma.topLeftCorner(d, d).diagonal().array() += rx * rx;
  g.sigma.bottomRightCorner(d, d).diagonal().array() += rv * rv;
  const Eigen::MatrixXd sxx = g.sigma.topLeftCorner(d, d);
  const Eigen::MatrixXd svx = g.sigma.bottomLeftCorner(d, d);
  // Eq. 7: A = Svx Sxx^-1 (solve with the SPD Sxx rather than inverting it).
  g.A = sxx.llt().solve(svx.transpose()).transpose();
  g.B = g.mu.tail(d) - g.A * g.mu.head(d);
  g.v = unit_or_axis(g.mu.tail(d));  // Eq. 14 normal, DEVIATION: the mean motion direction
  return g;
}

model::GaussianRecord fit_target_gaussian(const FitContext& ctx, int first, int last,
                                          double* radius_out, double rho_x_scale) {
  const int d = ctx.data.dim;
  Eigen::MatrixXd x, v;
  pool(ctx.data, first, last, nullptr, x, v);
  const Eigen::Index n = x.cols();
  model::GaussianRecord g;
  g.first_sample = first + 1;
  g.last_sample = last + 1;

  // Ridge fit of xi_dot = A xi over the samples off the target (plain least squares is
  // underdetermined when G^1 holds fewer than d of them).
  Eigen::MatrixXd xx = Eigen::MatrixXd::Zero(d, d);
  Eigen::MatrixXd vx = Eigen::MatrixXd::Zero(d, d);
  const double tiny = 1e-12 * ctx.diag;
  Eigen::Index off_target = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (x.col(i).norm() <= tiny) continue;
    xx += x.col(i) * x.col(i).transpose();
    vx += v.col(i) * x.col(i).transpose();
    ++off_target;
  }
  if (off_target == 0) {
    throw std::runtime_error(
        "the target Gaussian G^1 has no samples off the target; "
        "increase the end fraction or T");
  }
  const double ridge = ctx.params.ridge * xx.trace() / d;
  Eigen::MatrixXd a =
      (xx + ridge * Eigen::MatrixXd::Identity(d, d)).llt().solve(vx.transpose()).transpose();

  // Condition (e): clip the symmetric part's eigenvalues to <= -a1_clip max|eig(A)|.
  const double radius = spectral_radius(a);
  const Eigen::MatrixXd sym = 0.5 * (a + a.transpose());
  const Eigen::MatrixXd skew = 0.5 * (a - a.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(sym);
  Eigen::VectorXd lambda = es.eigenvalues();
  const double ceiling = -ctx.params.a1_clip * std::max(radius, 1e-12);
  for (Eigen::Index i = 0; i < d; ++i) lambda[i] = std::min(lambda[i], ceiling);
  a = es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose() + skew;
  if (radius_out) *radius_out = spectral_radius(a);

  // Sxx: second moment about the target (mu_x = 0), regularized.
  Eigen::MatrixXd sxx = x * x.transpose() / static_cast<double>(n);
  const double rx = rho_x_scale * rho_x_for(ctx, n) * ctx.diag;
  sxx.diagonal().array() += rx * rx;
  // Svv = A Sxx A^T + residual covariance + regularization keeps Sigma SPD (its Schur
  // complement is the residual covariance).
  Eigen::MatrixXd residual = v - a * x;
  const Eigen::VectorXd mean_res = residual.rowwise().mean();
  residual.colwise() -= mean_res;
  Eigen::MatrixXd svv =
      a * sxx * a.transpose() + residual * residual.transpose() / static_cast<double>(n);
  const double rv = ctx.params.rho_v * ctx.v_max;
  svv.diagonal().array() += rv * rv;

  g.A = a;
  g.B = Eigen::VectorXd::Zero(d);
  g.mu = Eigen::VectorXd::Zero(2 * d);
  g.sigma.resize(2 * d, 2 * d);
  g.sigma.topLeftCorner(d, d) = sxx;
  g.sigma.bottomLeftCorner(d, d) = a * sxx;
  g.sigma.topRightCorner(d, d) = (a * sxx).transpose();
  g.sigma.bottomRightCorner(d, d) = svv;
  g.v = unit_or_axis(g.B);
  return g;
}

void set_target_bias(model::GaussianRecord& g1,
                     const std::vector<const model::GaussianRecord*>& children) {
  const Eigen::Index d = g1.B.size();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(d);
  g1.B.setZero();
  double best = -std::numeric_limits<double>::infinity();
  for (const model::GaussianRecord* g2 : children) {
    const double log_ratio = log_gauss(zero, g2->mu.head(d), g2->sigma.topLeftCorner(d, d)) -
                             log_gauss(zero, zero, g1.sigma.topLeftCorner(d, d));
    if (!(log_ratio > best)) continue;
    best = log_ratio;
    g1.B = -std::exp(log_ratio) * g2->B;
  }
  // mu_v^1 = A^1 mu_x^1 + B^1 = B^1, since mu_x^1 = 0.
  g1.mu.tail(d) = g1.B;
  g1.v = unit_or_axis(g1.B);
}

}  // namespace bmds::trainer
