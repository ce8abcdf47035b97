#include "bmds/evaluation/dmp.hpp"

#include <cmath>
#include <stdexcept>

namespace bmds::evaluation {

Dmp::Dmp(const trainer::Demonstrations& demos, const Eigen::VectorXd& target,
         const DmpOptions& options)
    : options_(options), goal_(target) {
  const int n = options.num_basis;
  if (n < 2 || demos.empty()) throw std::invalid_argument("DMP: need >= 2 basis functions, demos");
  const int d = static_cast<int>(target.size());
  double total_time = 0.0;
  for (const auto& demo : demos) total_time += demo.time[demo.time.size() - 1] - demo.time[0];
  tau_s_ = total_time / static_cast<double>(demos.size());
  // Centres equally spaced in time along the phase, widths from the neighbours' spacing.
  centres_.resize(n);
  widths_.resize(n);
  for (int i = 0; i < n; ++i) centres_[i] = std::exp(-options.alpha_s * i / (n - 1));
  for (int i = 0; i + 1 < n; ++i) {
    const double gap = centres_[i] - centres_[i + 1];
    widths_[i] = 1.0 / (gap * gap);
  }
  widths_[n - 1] = widths_[n - 2];

  // LWR: w_i = sum psi_i xi f_target / sum psi_i xi^2 with xi = s (g - y0), pooled over demos.
  Eigen::MatrixXd num = Eigen::MatrixXd::Zero(d, n), den = Eigen::MatrixXd::Zero(d, n);
  for (const auto& demo : demos) {
    const Eigen::Index len = demo.pos.cols();
    const double tau = demo.time[len - 1] - demo.time[0];
    // Accelerations by central differences of the recorded velocities.
    Eigen::MatrixXd acc(d, len);
    for (Eigen::Index t = 0; t < len; ++t) {
      const Eigen::Index a = std::max<Eigen::Index>(t - 1, 0), b = std::min(t + 1, len - 1);
      acc.col(t) = (demo.vel.col(b) - demo.vel.col(a)) / (demo.time[b] - demo.time[a]);
    }
    for (Eigen::Index t = 0; t < len; ++t) {
      const double s = std::exp(-options.alpha_s * (demo.time[t] - demo.time[0]) / tau);
      for (int j = 0; j < d; ++j) {
        const double f_target =
            tau * tau * acc(j, t) -
            options.alpha_z * (options.beta_z * (goal_[j] - demo.pos(j, t)) - tau * demo.vel(j, t));
        const double xi = s * (goal_[j] - demo.pos(j, 0));
        for (int i = 0; i < n; ++i) {
          const double psi = std::exp(-widths_[i] * (s - centres_[i]) * (s - centres_[i]));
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
  throw std::logic_error("DMP: the velocity depends on the phase and the DMP's own state");
}

double Dmp::forcing(int i, double s, double y0) const {
  double sum = 0.0, sum_w = 0.0;
  for (int k = 0; k < options_.num_basis; ++k) {
    const double psi = std::exp(-widths_[k] * (s - centres_[k]) * (s - centres_[k]));
    sum += psi * weights_(i, k);
    sum_w += psi;
  }
  return (sum_w > 1e-300 ? sum / sum_w : 0.0) * s * (goal_[i] - y0);
}

Trajectory Dmp::rollout(const Eigen::VectorXd& start, const RolloutOptions& options) const {
  const int d = dim();
  if (start.size() != d) throw std::invalid_argument("DMP: roll-out start dimension mismatch");
  const long max_steps = static_cast<long>(std::ceil(options.time_limit_s / options.dt_s));
  Eigen::VectorXd y = start, z = Eigen::VectorXd::Zero(d), ydot = Eigen::VectorXd::Zero(d);
  double s = 1.0;
  std::vector<Eigen::VectorXd> kept{y};
  Trajectory out;
  out.end = RolloutEnd::kTimeLimit;
  long step = 0, entered = -1;
  for (;;) {
    const double dist = (y - options.target).norm();
    if (!std::isfinite(dist)) {
      out.end = RolloutEnd::kNonFinite;
      break;
    }
    // Still moving fast counts as passing through, not as converged.
    if (dist <= options.tolerance) {
      if (entered < 0) entered = step;
      if (step - entered >= options.settle_steps) {
        out.end = RolloutEnd::kConverged;
        break;
      }
    } else {
      entered = -1;
    }
    if (dist > options.divergence_radius) {
      out.end = RolloutEnd::kDiverged;
      break;
    }
    if (step >= max_steps) break;
    Eigen::VectorXd zdot(d);
    for (int i = 0; i < d; ++i) {
      zdot[i] = (options_.alpha_z * (options_.beta_z * (goal_[i] - y[i]) - z[i]) +
                 forcing(i, s, start[i])) /
                tau_s_;
    }
    ydot = z / tau_s_;
    y += options.dt_s * ydot;
    z += options.dt_s * zdot;
    s -= options.dt_s * options_.alpha_s * s / tau_s_;
    ++step;
    if (step % options.record_every == 0) kept.push_back(y);
  }
  if (step % options.record_every != 0) kept.push_back(y);
  out.pos.resize(d, static_cast<Eigen::Index>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) out.pos.col(static_cast<Eigen::Index>(i)) = kept[i];
  out.dt_s = options.dt_s * options.record_every;
  out.duration_s =
      static_cast<double>(out.end == RolloutEnd::kConverged ? entered : step) * options.dt_s;
  out.final_state = y;
  out.final_velocity = z / tau_s_;
  return out;
}

Eigen::MatrixXd Dmp::predict_along(const trainer::Demonstration& demo) const {
  const int d = dim();
  const Eigen::Index len = demo.pos.cols();
  Eigen::MatrixXd out(d, len);
  Eigen::VectorXd y = demo.pos.col(0), z = Eigen::VectorXd::Zero(d);
  double s = 1.0;
  for (Eigen::Index t = 0; t < len; ++t) {
    out.col(t) = z / tau_s_;
    if (t + 1 == len) break;
    // Sub-steps of at most 1 ms between the demo's time stamps (Euler is stiff at alpha_z 25).
    const double span = demo.time[t + 1] - demo.time[t];
    const int sub = std::max(1, static_cast<int>(std::ceil(span / 1e-3)));
    const double h = span / sub;
    for (int k = 0; k < sub; ++k) {
      Eigen::VectorXd zdot(d);
      for (int i = 0; i < d; ++i) {
        zdot[i] = (options_.alpha_z * (options_.beta_z * (goal_[i] - y[i]) - z[i]) +
                   forcing(i, s, demo.pos(i, 0))) /
                  tau_s_;
      }
      y += h * z / tau_s_;
      z += h * zdot;
      s -= h * options_.alpha_s * s / tau_s_;
    }
  }
  return out;
}

}  // namespace bmds::evaluation
