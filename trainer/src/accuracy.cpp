#include "bmds/trainer/accuracy.hpp"

#include <cmath>

#include "bmds/runtime/evaluate.hpp"

namespace bmds::trainer {

Eigen::MatrixXd training_points(const AlignedDemos& data) {
  Eigen::MatrixXd points(data.dim, data.num_samples * data.num_demos);
  for (int t = 0; t < data.num_samples; ++t) {
    points.middleCols(t * data.num_demos, data.num_demos) = data.pos[static_cast<size_t>(t)];
  }
  return points;
}

double error_term(const Eigen::VectorXd& xd, const Eigen::VectorXd& f, const TrainParameters& p) {
  const double norms = xd.norm() * f.norm() + p.eps;
  const double direction = 1.0 - xd.dot(f) / norms;
  return p.r * direction * direction + p.q * (xd - f).squaredNorm() / norms;
}

Accuracy accuracy(const Mixture& model, const AlignedDemos& data, DensityTable& training,
                  const TrainParameters& params) {
  const auto columns = training.columns(model.gaussians, model.packed);
  const model::PackedView view = model.view();
  std::vector<double> log_n(static_cast<size_t>(model.size()));
  double sum_sqrt = 0.0;
  double sum_terms = 0.0;
  int count = 0;
  for (int t = 1; t < data.num_samples; ++t) {  // t = 0 is the target sample: left out
    for (int i = 0; i < data.num_demos; ++i) {
      const Eigen::Index p = t * data.num_demos + i;
      gather(columns, p, log_n.data());
      const auto ev =
          evaluate_with_log_densities(view, training.points().col(p).data(), log_n.data());
      const Eigen::VectorXd xd = data.vel[static_cast<size_t>(t)].col(i);
      const double term = error_term(xd, ev.velocity, params);
      sum_sqrt += std::sqrt(term);
      sum_terms += term;
      ++count;
    }
  }
  Accuracy a;
  a.mean_sqrt = sum_sqrt / count;
  a.literal = std::sqrt(sum_terms / count);
  return a;
}

}  // namespace bmds::trainer
