#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "bmds/evaluation/dmp.hpp"
#include "bmds/evaluation/lwpr.hpp"
#include "bmds/evaluation/metrics.hpp"

using namespace bmds::evaluation;

TEST_CASE("LWPR reproduces a linear field and adds receptive fields on demand") {
  Eigen::Matrix2d a;
  a << -1.0, 0.5, -0.5, -2.0;
  const unsigned seed = 11;
  INFO("seed " << seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  bmds::trainer::Demonstration demo;
  const int n = 800;
  demo.pos.resize(2, n);
  demo.vel.resize(2, n);
  demo.time.resize(n);
  for (int t = 0; t < n; ++t) {
    demo.pos.col(t) = Eigen::Vector2d(u(rng), u(rng));
    demo.vel.col(t) = a * demo.pos.col(t);
    demo.time[t] = t;
  }
  LwprOptions options;
  options.seed = seed;
  const Lwpr model({demo}, options);
  // Receptive fields at spacing ~ 1.8 sigma over a square of side 20, sigma = 0.06 * 28.
  CHECK(model.size() > 10);
  CHECK(model.size() < 200);
  CHECK(model.regressors()[0].num_receptive_fields() ==
        model.regressors()[1].num_receptive_fields());
  std::uniform_real_distribution<double> inner(-8.0, 8.0);
  std::vector<Eigen::Vector2d> probes;
  for (int i = 0; i < 200; ++i) probes.emplace_back(inner(rng), inner(rng));
  auto worst_error = [&](const Lwpr& m) {
    double worst = 0.0;
    for (const auto& x : probes) {
      worst = std::max(worst, (m.velocity(x) - a * x).norm() / (a.norm() * x.norm()));
    }
    return worst;
  };
  // Every local model can be exact (PLS with n projections is local least squares); what is
  // left is the incremental estimate's lag behind its moving means, which more passes shrink.
  const double worst8 = worst_error(model);
  options.epochs = 30;
  const double worst30 = worst_error(Lwpr({demo}, options));
  INFO("worst relative error: 8 epochs " << worst8 << ", 30 epochs " << worst30);
  CHECK(worst8 < 0.02);
  CHECK(worst30 < 0.5 * worst8);
}

namespace {

// A minimum-jerk reach from y0 to 0 in T seconds, sampled at dt.
bmds::trainer::Demonstration min_jerk(const Eigen::Vector2d& y0, double duration, int samples) {
  bmds::trainer::Demonstration demo;
  demo.pos.resize(2, samples);
  demo.vel.resize(2, samples);
  demo.time.resize(samples);
  for (int t = 0; t < samples; ++t) {
    const double tau = static_cast<double>(t) / (samples - 1);
    const double shape = 10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5);
    const double rate = (30 * tau * tau - 60 * std::pow(tau, 3) + 30 * std::pow(tau, 4)) / duration;
    demo.time[t] = tau * duration;
    demo.pos.col(t) = y0 * (1.0 - shape);
    demo.vel.col(t) = -y0 * rate;
  }
  return demo;
}

}  // namespace

TEST_CASE("DMP reaches its goal from anywhere and reproduces its demonstration") {
  const auto demo = min_jerk(Eigen::Vector2d(-30.0, 12.0), 2.0, 801);
  DmpOptions options;
  options.num_basis = 25;
  const Dmp dmp({demo}, Eigen::Vector2d::Zero(), options);
  CHECK(dmp.tau_s() == Approx(2.0));
  CHECK(dmp.num_parameters() == 2 * 25 + 3);
  CHECK_THROWS_AS(dmp.velocity(Eigen::Vector2d::Zero()), std::logic_error);
  RolloutOptions ro;
  ro.target = Eigen::Vector2d::Zero();
  ro.dt_s = 0.001;
  ro.time_limit_s = 10.0;
  ro.tolerance = 1e-3;
  for (const Eigen::Vector2d& start : {Eigen::Vector2d(-30.0, 12.0), Eigen::Vector2d(5.0, 40.0)}) {
    const Trajectory path = dmp.rollout(start, ro);
    CHECK(path.end == RolloutEnd::kConverged);
  }
  // Reproduction: the path from the demo's start follows the demo closely.
  const Trajectory path = dmp.rollout(demo.pos.col(0), ro);
  const double f = frechet_distance(resample_linear(path.pos, 200), resample_linear(demo.pos, 200));
  INFO("Frechet distance to the demo " << f);
  CHECK(f < 0.5);  // of a 32 mm reach
  const Eigen::MatrixXd vel = dmp.predict_along(demo);
  CHECK(velocity_rmse(demo.vel, vel) < 0.05 * demo.vel.colwise().norm().maxCoeff());
}
