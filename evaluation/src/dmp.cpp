#include "bmds/evaluation/dmp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bmds::evaluation {
namespace {

// The canonical system's closed-form solution from rest at x~ = 0 (critically damped,
// beta = alpha / 4, so both eigenvalues are -a / tau with a = alpha / 2):
//   x~(t) = 1 - (1 + a t / tau) exp(-a t / tau),   v~(t) = tau x~'(t) = a^2 (t / tau) exp(-a t /
//   tau)
double canonical_x(double alpha, double t_rel) {
  const double a = 0.5 * alpha;
  return 1.0 - (1.0 + a * t_rel) * std::exp(-a * t_rel);
}
double canonical_v(double alpha, double t_rel) {
  const double a = 0.5 * alpha;
  return a * a * t_rel * std::exp(-a * t_rel);
}

}  // namespace

Dmp::Dmp(const trainer::Demonstrations& demos, const Eigen::VectorXd& target,
         const DmpOptions& options)
    : options_(options), goal_(target) {
  const int n = options.num_basis;
  if (n < 2 || demos.empty()) throw std::invalid_argument("DMP: need >= 2 basis functions, demos");
  const int d = static_cast<int>(target.size());
  const double alpha = options.alpha, beta = alpha / 4.0;
  double total_time = 0.0;
  for (const auto& demo : demos) total_time += demo.time[demo.time.size() - 1] - demo.time[0];
  tau_s_ = total_time / static_cast<double>(demos.size());
  // Centres at x~ of equally spaced times over the movement (x~ itself crowds towards 1), widths
  // from the neighbours' spacing.
  centres_.resize(n);
  widths_.resize(n);
  for (int i = 0; i < n; ++i) centres_[i] = canonical_x(alpha, static_cast<double>(i) / (n - 1));
  for (int i = 0; i + 1 < n; ++i) {
    const double gap = centres_[i + 1] - centres_[i];
    widths_[i] = 1.0 / (gap * gap);
  }
  widths_[n - 1] = widths_[n - 2];

  // LWR: w_i = sum psi_i xi f_target / sum psi_i xi^2, xi = v~ (g - y0), pooled over demos.
  Eigen::MatrixXd num = Eigen::MatrixXd::Zero(d, n), den = Eigen::MatrixXd::Zero(d, n);
  for (const auto& demo : demos) {
    const Eigen::Index len = demo.pos.cols();
    const double tau = demo.time[len - 1] - demo.time[0];
    // z along the demonstration: tau z' = alpha (beta (g - y_demo) - z), from rest (z = 0, as
    // a roll-out starts), Euler in sub-steps of at most 1 ms, y interpolated.
    Eigen::VectorXd z = Eigen::VectorXd::Zero(d);
    for (Eigen::Index t = 0; t < len; ++t) {
      if (t > 0) {
        const double span = demo.time[t] - demo.time[t - 1];
        const int sub = std::max(1, static_cast<int>(std::ceil(span / 1e-3)));
        for (int k = 0; k < sub; ++k) {
          const double frac = (k + 0.5) / sub;
          const Eigen::VectorXd y = (1.0 - frac) * demo.pos.col(t - 1) + frac * demo.pos.col(t);
          z += (span / sub) * alpha * (beta * (goal_ - y) - z) / tau;
        }
      }
      const double t_rel = (demo.time[t] - demo.time[0]) / tau;
      const double x = canonical_x(alpha, t_rel), v = canonical_v(alpha, t_rel);
      for (int j = 0; j < d; ++j) {
        const double f_target = tau * demo.vel(j, t) - z[j];
        const double xi = v * (goal_[j] - demo.pos(j, 0));
        for (int i = 0; i < n; ++i) {
          const double psi = std::exp(-widths_[i] * (x - centres_[i]) * (x - centres_[i]));
          num(j, i) += psi * xi * f_target;
          den(j, i) += psi * xi * xi;
        }
      }
    }
  }
  weights_ = (num.array() / (den.array() + 1e-10)).matrix();
}

int Dmp::num_parameters() const {
  return dim() * options_.num_basis + dim() + 1;
}

Eigen::VectorXd Dmp::velocity(const Eigen::VectorXd&) const {
  throw std::logic_error("DMP: the velocity depends on the canonical and the DMP's own state");
}

double Dmp::forcing(int i, double x_norm, double v_norm, double y0) const {
  double sum = 0.0, sum_w = 0.0;
  for (int k = 0; k < options_.num_basis; ++k) {
    const double psi = std::exp(-widths_[k] * (x_norm - centres_[k]) * (x_norm - centres_[k]));
    sum += psi * weights_(i, k);
    sum_w += psi;
  }
  return (sum_w > 1e-300 ? sum / sum_w : 0.0) * v_norm * (goal_[i] - y0);
}

// y' = (z + f) / tau.
Eigen::VectorXd Dmp::velocity_of(const State& s, const Eigen::VectorXd& y0) const {
  Eigen::VectorXd ydot(dim());
  for (int i = 0; i < dim(); ++i) ydot[i] = (s.z[i] + forcing(i, s.x, s.v, y0[i])) / tau_s_;
  return ydot;
}

void Dmp::step(State& s, const Eigen::VectorXd& ydot, double h) const {
  const double alpha = options_.alpha, beta = alpha / 4.0;
  const Eigen::VectorXd zdot = alpha * (beta * (goal_ - s.y) - s.z) / tau_s_;
  const double vdot = alpha * (beta * (1.0 - s.x) - s.v) / tau_s_;
  const double xdot = s.v / tau_s_;
  s.y += h * ydot;
  s.z += h * zdot;
  s.x += h * xdot;
  s.v += h * vdot;
}

Trajectory Dmp::rollout(const Eigen::VectorXd& start, const RolloutOptions& options) const {
  const int d = dim();
  if (start.size() != d) throw std::invalid_argument("DMP: roll-out start dimension mismatch");
  RolloutTracker tracker(start, options, false);
  State s{start, Eigen::VectorXd::Zero(d)};
  Eigen::VectorXd ydot = velocity_of(s, start);
  while (!tracker.ends(s.y, ydot)) {
    step(s, ydot, options.dt_s);
    ydot = velocity_of(s, start);
    tracker.stepped(s.y);
  }
  return tracker.finish(s.y, ydot);
}

Eigen::MatrixXd Dmp::predict_along(const trainer::Demonstration& demo) const {
  const int d = dim();
  const Eigen::Index len = demo.pos.cols();
  const Eigen::VectorXd y0 = demo.pos.col(0);
  Eigen::MatrixXd out(d, len);
  State s{y0, Eigen::VectorXd::Zero(d)};
  for (Eigen::Index t = 0; t < len; ++t) {
    out.col(t) = velocity_of(s, y0);
    if (t + 1 == len) break;
    // Sub-steps of at most 1 ms between the demo's time stamps.
    const double span = demo.time[t + 1] - demo.time[t];
    const int sub = std::max(1, static_cast<int>(std::ceil(span / 1e-3)));
    for (int k = 0; k < sub; ++k) step(s, velocity_of(s, y0), span / sub);
  }
  return out;
}

}  // namespace bmds::evaluation
