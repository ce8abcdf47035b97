#include "bmds/trainer/convergence.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "bmds/runtime/evaluate.hpp"

namespace bmds::trainer {

double stable_step(const Mixture& model, double demo_dt_s) {
  const Eigen::MatrixXd& a1 = model.gaussians.front().A;
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(a1, false).eigenvalues();
  double dt = demo_dt_s;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    const double re = std::abs(lambda[i].real());
    const double mag2 = std::norm(lambda[i]);
    if (mag2 > 0.0) dt = std::min(dt, re / mag2);  // half of the Euler stability bound
  }
  return dt;
}

ConvergenceResult simulate(const Mixture& model, const std::vector<Eigen::VectorXd>& starts,
                           const IntegrationSettings& settings) {
  ConvergenceResult result;
  result.starts = static_cast<int>(starts.size());
  const model::PackedView view = model.view();
  const long max_steps = static_cast<long>(std::ceil(settings.max_time_s / settings.dt_s));
  const double radius2 = settings.radius * settings.radius;
  for (const Eigen::VectorXd& start : starts) {
    Eigen::VectorXd x = start;
    bool inside = true;
    bool first = true;
    bool reached = false;
    long step = 0;
    for (; step <= max_steps; ++step) {
      if (x.squaredNorm() < radius2) {
        reached = true;
        break;
      }
      const auto ev = evaluate_centred(view, x.data());
      if (ev.status != Status::kOk) break;
      if (!first && ev.in_domain != inside) ++result.domain_switches;
      inside = ev.in_domain;
      first = false;
      x += settings.dt_s * ev.velocity;
    }
    if (reached) {
      ++result.converged;
      result.slowest_s = std::max(result.slowest_s, static_cast<double>(step) * settings.dt_s);
    } else {
      result.failed.push_back(start);
    }
  }
  return result;
}

}  // namespace bmds::trainer
