// How far the runtime's evaluation of Eq. 10 (unit roundoff u: 2^-53 double, 2^-24 float) and
// the dense oracle's (double) may lie apart at a state without either being wrong: first-order
// bounds on the rounding error of each quantity that decides the region or D, and of f itself,
// from the operation counts of the two implementations (Higham, "Accuracy and Stability of
// Numerical Algorithms": a sum or dot product of n terms errs by at most n u sum|terms|).
//
// log N_k = c_k - q/2, q = |W (x - mu)|^2 (runtime: stored W = L^-1, float-rounded data; oracle:
// explicit inverse and determinant):
//   E_k = (d+3) u (|c_k| + q + 2 sum_i |y_i| Y_i)      the runtime's arithmetic and rounded data,
//         + (d+3) u_d (|c_k| + q)                       the oracle's arithmetic,
//         + 4 d kappa_k u_d (q + 1)                     W, c, the inverse and the determinant,
//                                                       each computed from Sxx^k (condition
//                                                       number kappa_k) in double,
//   with y = W (x - mu) and Y_i = sum_j<=i |W_ij| (|x_j - mu_j| + |x_j| + |mu_j| + |xi*_j|): the
//   magnitudes through which the rounding of x, mu, the target and W reaches q.
// The nearest Gaussian: E_nearest + E_second. D (log p against log delta): the weighted mean of
// the E_k, the K exps (2 ulp each) and the sum, the stored log(delta K), and the terms the runtime
// skips below exp(-40) (float: exp(-20)) of the largest. The plane: (d+3)(u + u_d) sum_i
// |v_i| (|x_i| + |mu_i| + |xi*_i|). The velocity, where both agree on region and D: each affine
// term's (d+4)(u + u_d) (sum_j |A_ij| (|x_j| + |xi*_j|) + |B_i|), plus the weights' error
// h (1 - h) (E_lo + E_hi) + 4 (u + u_d) times |f_lo,i - f_hi,i|.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <vector>

#include "support/dense_oracle.hpp"

namespace bmds::test {

struct DecisionBounds {
  double nearest = 0;        ///< on |log N_nearest - log N_second| (OracleResult::nearest_gap)
  double domain = 0;         ///< on |log p - log delta| (OracleResult::domain_gap)
  double plane = 0;          ///< on |v^j . (x - mu^j)| (OracleResult::plane_value)
  Eigen::VectorXd velocity;  ///< per component of f, where both agree on region and D
};

class RoundingBounds {
 public:
  /// `unit_roundoff`: the runtime's, 2^-53 for double or 2^-24 for float.
  RoundingBounds(const model::ModelFile& model, double unit_roundoff)
      : model_(model), u_(unit_roundoff) {
    const int d = model.dim;
    for (const auto& g : model.gaussians) {
      const Eigen::MatrixXd sxx = g.sigma.topLeftCorner(d, d);
      PerGaussian p;
      const Eigen::MatrixXd l = Eigen::LLT<Eigen::MatrixXd>(sxx).matrixL();
      p.w = l.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(d, d));
      p.log_norm = -0.5 * d * std::log(2 * M_PI) - l.diagonal().array().log().sum();
      const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sxx).eigenvalues();
      p.kappa = eig.maxCoeff() / eig.minCoeff();
      gaussians_.push_back(p);
    }
  }

  /// The bounds at xi (original coordinates), given the oracle's evaluation there.
  DecisionBounds at(const Eigen::VectorXd& xi, const OracleResult& oracle) const {
    const int d = model_.dim;
    const int num_k = static_cast<int>(model_.gaussians.size());
    const double ud = std::numeric_limits<double>::epsilon() / 2;
    const double both = u_ + ud;
    const Eigen::VectorXd x = xi - model_.target;
    const Eigen::VectorXd t_abs = model_.target.cwiseAbs();
    std::vector<double> log_n(static_cast<std::size_t>(num_k)), err(log_n.size());
    for (int k = 0; k < num_k; ++k) {
      const auto& g = model_.gaussians[static_cast<std::size_t>(k)];
      const PerGaussian& p = gaussians_[static_cast<std::size_t>(k)];
      const Eigen::VectorXd mu = g.mu.head(d);
      const Eigen::VectorXd y = p.w * (x - mu);
      const Eigen::VectorXd reach =
          (x - mu).cwiseAbs() + x.cwiseAbs() + mu.cwiseAbs() + t_abs;  // what rounding touches
      const Eigen::VectorXd y_mag = p.w.cwiseAbs() * reach;
      const double q = y.squaredNorm();
      log_n[static_cast<std::size_t>(k)] = p.log_norm - 0.5 * q;
      err[static_cast<std::size_t>(k)] =
          (d + 3) * u_ * (std::abs(p.log_norm) + q + 2 * y.cwiseAbs().dot(y_mag)) +
          (d + 3) * ud * (std::abs(p.log_norm) + q) + 4 * d * p.kappa * ud * (q + 1);
    }
    DecisionBounds b;
    b.nearest = err[static_cast<std::size_t>(oracle.nearest)] +
                err[static_cast<std::size_t>(oracle.second)];
    // D: log p = log_max + log sum exp(l_k - log_max), its error the weighted mean of the E_k.
    double log_max = -HUGE_VAL;
    for (double l : log_n) log_max = std::max(log_max, l);
    double sum = 0, weighted = 0;
    for (int k = 0; k < num_k; ++k) {
      const double e = std::exp(log_n[static_cast<std::size_t>(k)] - log_max);
      sum += e;
      weighted += e * err[static_cast<std::size_t>(k)];
    }
    const double skipped = num_k * std::exp(u_ > 1e-10 ? -20.0 : -40.0);
    const double log_delta_k = std::log(model_.delta) + std::log(static_cast<double>(num_k));
    b.domain = (sum > 0 ? weighted / sum : 0) + (num_k + 6) * both + skipped +
               2 * both * std::abs(log_delta_k);
    if (oracle.nearest > 0) {
      const auto& g = model_.gaussians[static_cast<std::size_t>(oracle.nearest)];
      const Eigen::VectorXd mu = g.mu.head(d);
      b.plane = (d + 3) * both * g.v.cwiseAbs().dot(x.cwiseAbs() + mu.cwiseAbs() + t_abs);
    }
    b.velocity = Eigen::VectorXd::Zero(d);
    const auto affine_magnitude = [&](int k, bool with_bias) {
      const auto& g = model_.gaussians[static_cast<std::size_t>(k)];
      Eigen::VectorXd m = g.A.cwiseAbs() * (x.cwiseAbs() + t_abs);
      if (with_bias) m += g.B.cwiseAbs();
      return m;
    };
    if (!oracle.in_domain) {
      b.velocity = (d + 4) * both * affine_magnitude(0, false);
    } else if (oracle.region == num_k) {
      b.velocity = (d + 4) * both * affine_magnitude(num_k - 1, true);
    } else {
      const int lo = oracle.region - 1;
      const auto& g_lo = model_.gaussians[static_cast<std::size_t>(lo)];
      const auto& g_hi = model_.gaussians[static_cast<std::size_t>(lo + 1)];
      const Eigen::VectorXd spread = ((g_lo.A * x + g_lo.B) - (g_hi.A * x + g_hi.B)).cwiseAbs();
      const double h = oracle.h_lo;
      const double weight_error =
          h * (1 - h) *
              (err[static_cast<std::size_t>(lo)] + err[static_cast<std::size_t>(lo + 1)]) +
          4 * both;
      b.velocity =
          (d + 4) * both * affine_magnitude(lo, true).cwiseMax(affine_magnitude(lo + 1, true)) +
          weight_error * spread;
    }
    return b;
  }

 private:
  struct PerGaussian {
    Eigen::MatrixXd w;  ///< L^-1, Sxx = L L^T
    double log_norm = 0;
    double kappa = 1;  ///< condition number of Sxx
  };
  const model::ModelFile& model_;
  double u_;
  std::vector<PerGaussian> gaussians_;
};

/// Whether a region or D disagreement between the runtime and the oracle at this state is
/// explained by rounding: one of the deciding quantities lies within its bound of the tie.
inline bool within_rounding(const OracleResult& o, const DecisionBounds& b) {
  return std::abs(o.nearest_gap) <= b.nearest || std::abs(o.domain_gap) <= b.domain ||
         (o.nearest > 0 && std::abs(o.plane_value) <= b.plane);
}

}  // namespace bmds::test
