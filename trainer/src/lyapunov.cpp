#include "bmds/trainer/lyapunov.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace bmds::trainer {
namespace {

constexpr double kSharpness = 20.0;  // softplus(k c) / k: close to max(0, c), still smooth
constexpr int kMaxSamples = 2000;
constexpr int kIterations = 300;

// sym(xi v^T) / (|xi| |v|) of every moving sample away from the target.
std::vector<Eigen::MatrixXd> sample_terms(const PreprocessedDemos& demos) {
  std::vector<Eigen::MatrixXd> all;
  for (size_t j = 0; j < demos.pos.size(); ++j) {
    for (Eigen::Index t = 0; t < demos.pos[j].cols(); ++t) {
      const Eigen::VectorXd x = demos.pos[j].col(t), v = demos.vel[j].col(t);
      const double norms = x.norm() * v.norm();
      if (v.norm() < 0.01 * demos.v_max || !(norms > 0.0)) continue;
      const Eigen::MatrixXd outer = x * v.transpose();
      all.push_back(0.5 * (outer + outer.transpose()) / norms);
    }
  }
  if (all.size() <= static_cast<size_t>(kMaxSamples)) return all;
  std::vector<Eigen::MatrixXd> picked;
  for (int i = 0; i < kMaxSamples; ++i) picked.push_back(all[i * all.size() / kMaxSamples]);
  return picked;
}

double softplus(double z) {
  return z > 0.0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z));
}

// The loss at P = d L L^T / tr(L L^T) and its gradient with respect to L.
double loss(const std::vector<Eigen::MatrixXd>& terms, const Eigen::MatrixXd& L,
            Eigen::MatrixXd* gradient) {
  const double d = static_cast<double>(L.rows());
  const Eigen::MatrixXd raw = L * L.transpose();
  const double trace = raw.trace();
  const Eigen::MatrixXd P = d * raw / trace;
  double sum = 0.0;
  Eigen::MatrixXd dP = Eigen::MatrixXd::Zero(L.rows(), L.cols());
  for (const Eigen::MatrixXd& s : terms) {
    const double c = (P.array() * s.array()).sum();
    sum += softplus(kSharpness * c) / kSharpness;
    dP += s / (1.0 + std::exp(-kSharpness * c));  // d softplus(k c) / k / dc = sigmoid(k c)
  }
  const double n = static_cast<double>(terms.size());
  if (gradient) {
    dP /= n;  // through P = d raw / tr(raw), then raw = L L^T
    const Eigen::MatrixXd d_raw = d / trace *
                                  (dP - (dP.array() * raw.array()).sum() / trace *
                                            Eigen::MatrixXd::Identity(L.rows(), L.cols()));
    *gradient = 2.0 * d_raw * L;
  }
  return sum / n;
}

}  // namespace

Eigen::MatrixXd learn_lyapunov(const PreprocessedDemos& demos) {
  const int d = demos.dim;
  const std::vector<Eigen::MatrixXd> terms = sample_terms(demos);
  Eigen::MatrixXd L = Eigen::MatrixXd::Identity(d, d);
  if (!terms.empty()) {
    Eigen::MatrixXd g;
    double value = loss(terms, L, &g);
    double step = 1.0;
    for (int it = 0; it < kIterations && step > 1e-12; ++it) {
      const Eigen::MatrixXd next = (L - step * g).triangularView<Eigen::Lower>();
      Eigen::MatrixXd g_next;
      const double next_value = loss(terms, next, &g_next);
      if (next_value < value - 1e-4 * step * g.squaredNorm()) {  // Armijo: accept, grow
        L = next;
        value = next_value;
        g = g_next;
        step *= 1.5;
      } else {
        step *= 0.5;
      }
    }
  }
  // Trace d, and eigenvalues at least 1e-3: V stays a norm no flatter than that.
  const Eigen::MatrixXd raw = L * L.transpose();
  Eigen::MatrixXd P =
      static_cast<double>(d) * raw / raw.trace() + 1e-3 * Eigen::MatrixXd::Identity(d, d);
  return 0.5 * (P + P.transpose());  // exactly symmetric: a + b == b + a
}

double lyapunov_ascent_fraction(const PreprocessedDemos& demos, const Eigen::MatrixXd& P) {
  long moving = 0, ascending = 0;
  for (size_t j = 0; j < demos.pos.size(); ++j) {
    for (Eigen::Index t = 0; t < demos.pos[j].cols(); ++t) {
      const Eigen::VectorXd v = demos.vel[j].col(t);
      if (v.norm() < 0.01 * demos.v_max) continue;
      ++moving;
      ascending += demos.pos[j].col(t).dot(P * v) > 0.0;
    }
  }
  return moving > 0 ? static_cast<double>(ascending) / static_cast<double>(moving) : 0.0;
}

}  // namespace bmds::trainer
