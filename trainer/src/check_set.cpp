#include "bmds/trainer/check_set.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "bmds/trainer/random.hpp"

namespace bmds::trainer {
namespace {

// Mahalanobis radius where N_k = delta (0 when N_k never reaches delta).
double domain_radius(const Mixture& m, int k) {
  const double log_delta = m.packed.log_delta_k - std::log(static_cast<double>(m.size()));
  const double excess = m.packed.log_norm[static_cast<size_t>(k)] - log_delta;
  return excess > 0.0 ? std::sqrt(2.0 * excess) : 0.0;
}

Eigen::MatrixXd position_covariance(const model::GaussianRecord& g) {
  const Eigen::Index d = g.B.size();
  return g.sigma.topLeftCorner(d, d);
}

}  // namespace

void enlarged_box(const PreprocessedDemos& demos, double factor, Eigen::VectorXd& lo,
                  Eigen::VectorXd& hi) {
  const Eigen::VectorXd centre = 0.5 * (demos.box_min + demos.box_max);
  const Eigen::VectorXd half = 0.5 * factor * (demos.box_max - demos.box_min);
  lo = centre - half;
  hi = centre + half;
}

CheckSet make_check_set(const Mixture& initial, const PreprocessedDemos& demos,
                        const AlignedDemos& aligned, const TrainParameters& params,
                        std::uint64_t seed, int sampled_count, bool uniform_in_2d) {
  const int d = demos.dim;
  CheckSet set;
  set.seed = seed;
  Eigen::VectorXd box_lo, box_hi;
  enlarged_box(demos, 1.5, box_lo, box_hi);
  set.box_min = box_lo;
  set.box_max = box_hi;
  Random rng(seed);

  if (d <= 2) {
    for (int k = 0; k < initial.size(); ++k) {
      const Eigen::MatrixXd s = position_covariance(initial.gaussians[static_cast<size_t>(k)]);
      const Eigen::VectorXd mu = initial.gaussians[static_cast<size_t>(k)].mu.head(d);
      const Eigen::VectorXd half = domain_radius(initial, k) * s.diagonal().cwiseSqrt();
      set.box_min = set.box_min.cwiseMin(mu - half);
      set.box_max = set.box_max.cwiseMax(mu + half);
    }
    if (uniform_in_2d) {
      set.kind = "uniform";
      set.points.resize(d, sampled_count);
      for (Eigen::Index p = 0; p < sampled_count; ++p) {
        for (int j = 0; j < d; ++j) set.points(j, p) = rng.uniform(set.box_min[j], set.box_max[j]);
      }
      return set;
    }
    const int n = d == 1 ? params.grid_per_side * params.grid_per_side : params.grid_per_side;
    set.kind = d == 1 ? "grid " + std::to_string(n)
                      : "grid " + std::to_string(n) + "x" + std::to_string(n);
    const Eigen::Index total = d == 1 ? n : static_cast<Eigen::Index>(n) * n;
    set.points.resize(d, total);
    const Eigen::VectorXd step = (set.box_max - set.box_min) / (n - 1);
    for (Eigen::Index p = 0; p < total; ++p) {
      set.points(0, p) = set.box_min[0] + step[0] * static_cast<double>(p % n);
      if (d == 2) set.points(1, p) = set.box_min[1] + step[1] * static_cast<double>(p / n);
    }
    return set;
  }

  set.kind = "sampled";
  set.points.resize(d, sampled_count);
  const int radial = sampled_count / 2;
  const int near_demo = sampled_count * 35 / 100;
  Eigen::Index p = 0;
  for (; p < radial; ++p) {
    const int k = static_cast<int>(p % initial.size());
    const model::GaussianRecord& g = initial.gaussians[static_cast<size_t>(k)];
    const Eigen::MatrixXd lower = position_covariance(g).llt().matrixL();
    Eigen::VectorXd u(d);
    for (int i = 0; i < d; ++i) u[i] = rng.normal();
    u.normalize();
    const double radius = 1.2 * domain_radius(initial, k) * rng.uniform();
    set.points.col(p) = g.mu.head(d) + lower * (radius * u);
  }
  for (; p < radial + near_demo; ++p) {
    const size_t t = rng.index(static_cast<size_t>(aligned.num_samples));
    const Eigen::Index i =
        static_cast<Eigen::Index>(rng.index(static_cast<size_t>(aligned.num_demos)));
    Eigen::VectorXd noise(d);
    for (int j = 0; j < d; ++j) noise[j] = 0.03 * demos.diag * rng.normal();
    set.points.col(p) = aligned.pos[t].col(i) + noise;
  }
  for (; p < sampled_count; ++p) {
    for (int j = 0; j < d; ++j) set.points(j, p) = rng.uniform(box_lo[j], box_hi[j]);
  }
  return set;
}

}  // namespace bmds::trainer
