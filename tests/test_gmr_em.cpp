#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "bmds/evaluation/gmr_em.hpp"

using namespace bmds::evaluation;

namespace {

// Samples of the linear field xi_dot = A xi at points spread over a square (so that every
// Gaussian sees a full-rank position covariance and Eq. 7 can recover A exactly).
bmds::trainer::Demonstrations linear_demos(const Eigen::Matrix2d& a, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  bmds::trainer::Demonstration demo;
  const int n = 600;
  demo.pos.resize(2, n);
  demo.vel.resize(2, n);
  demo.time.resize(n);
  for (int t = 0; t < n; ++t) {
    demo.pos.col(t) = Eigen::Vector2d(u(rng), u(rng));
    demo.vel.col(t) = a * demo.pos.col(t);
    demo.time[t] = 0.01 * t;
  }
  return {demo};
}

}  // namespace

TEST_CASE("GMR-EM reproduces a linear field (Eq. 7 on exactly linear data)") {
  Eigen::Matrix2d a;
  a << -1.0, 0.5, -0.5, -2.0;
  GmrEmOptions options;
  options.num_gaussians = 3;
  options.seed = 7;
  INFO("seed " << options.seed);
  const auto demos = linear_demos(a, 7);
  const GmrEm model(demos, Eigen::Vector2d::Zero(), options);
  double prior_sum = 0.0;
  for (double p : model.gmm().priors) prior_sum += p;
  CHECK(prior_sum == Approx(1.0));
  CHECK(model.size() == 3);
  CHECK(model.num_parameters() == 3 * (4 + 10) + 2);
  double worst = 0.0;
  for (const auto& demo : demos) {
    for (Eigen::Index t = 0; t < demo.pos.cols(); t += 7) {
      const Eigen::Vector2d want = a * demo.pos.col(t);
      const Eigen::Vector2d got = model.velocity(demo.pos.col(t));
      worst = std::max(worst, (got - want).norm() / (a.norm() * demo.pos.col(t).norm()));
    }
  }
  INFO("worst relative velocity error " << worst);
  CHECK(worst < 1e-3);
}

TEST_CASE("GMM-EM is deterministic for a seed and its likelihood is finite") {
  Eigen::Matrix2d a;
  a << -1.0, 0.0, 0.0, -1.0;
  GmrEmOptions options;
  options.num_gaussians = 4;
  options.seed = 42;
  INFO("seed " << options.seed);
  const auto demos = linear_demos(a, 42);
  const GmrEm m1(demos, Eigen::Vector2d::Zero(), options);
  const GmrEm m2(demos, Eigen::Vector2d::Zero(), options);
  CHECK(std::isfinite(m1.gmm().mean_log_likelihood));
  for (size_t k = 0; k < 4; ++k) CHECK(m1.gmm().means[k] == m2.gmm().means[k]);
}
