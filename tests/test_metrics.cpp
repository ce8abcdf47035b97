#include <catch2/catch.hpp>
#include <cmath>

#include "bmds/evaluation/metrics.hpp"

using namespace bmds::evaluation;

namespace {
Eigen::MatrixXd cols(std::initializer_list<std::initializer_list<double>> columns) {
  const Eigen::Index n = static_cast<Eigen::Index>(columns.size());
  const Eigen::Index d = static_cast<Eigen::Index>(columns.begin()->size());
  Eigen::MatrixXd m(d, n);
  Eigen::Index j = 0;
  for (const auto& c : columns) {
    Eigen::Index i = 0;
    for (double v : c) m(i++, j) = v;
    ++j;
  }
  return m;
}
}  // namespace

TEST_CASE("e_bar (Eq. 3) both forms on a hand-computed pair of samples") {
  const Eigen::MatrixXd demo = cols({{1, 0}, {2, 0}});
  const Eigen::MatrixXd model = cols({{0, 1}, {2, 0}});
  // Sample 1: orthogonal, same length: r * 1^2 + q * |(1,-1)|^2 / (1 + eps).
  const double t1 = 0.6 + 0.4 * 2.0 / 1.0001;
  // Sample 2: identical: only eps keeps the direction term from vanishing.
  const double dir2 = 1.0 - 4.0 / (4.0 + 1e-4);
  const double t2 = 0.6 * dir2 * dir2;
  CHECK(ebar_term(demo.col(0), model.col(0), {}) == Approx(t1).epsilon(1e-14));
  CHECK(ebar_mean_of_roots(demo, model) == Approx((std::sqrt(t1) + std::sqrt(t2)) / 2));
  CHECK(ebar_root_of_mean(demo, model) == Approx(std::sqrt((t1 + t2) / 2)));
  CHECK(ebar_mean_of_roots(demo, demo) < 1e-4);
  CHECK_THROWS_AS(ebar_mean_of_roots(demo, cols({{1, 0}})), std::invalid_argument);
}

TEST_CASE("velocity RMSE: both definitions") {
  const Eigen::MatrixXd demo = cols({{3, 4}, {0, 0}});
  const Eigen::MatrixXd model = cols({{0, 0}, {0, 0}});
  CHECK(velocity_rmse(demo, model) == Approx(std::sqrt(12.5)));
  CHECK(velocity_rmse_lasa(demo, model) == Approx(2.5 / std::sqrt(2.0)));
}

TEST_CASE("e_dot = mean |1 - cos| skips zero velocities") {
  const Eigen::MatrixXd demo = cols({{1, 0}, {1, 0}, {0, 0}});
  const Eigen::MatrixXd model = cols({{1, 1}, {-1, 0}, {1, 0}});
  CHECK(cosine_error(demo, model) == Approx(((1.0 - std::sqrt(0.5)) + 2.0) / 2));
}

TEST_CASE("DTW: cumulative cost and path length") {
  const DtwResult same = dtw_distance(cols({{0}, {1}, {2}}), cols({{0}, {0}, {1}, {2}}));
  CHECK(same.cumulative == 0.0);
  CHECK(same.path_length == 4);
  const DtwResult r = dtw_distance(cols({{0}, {1}, {2}, {3}}), cols({{0}, {3}}));
  CHECK(r.cumulative == Approx(2.0));  // (0,0) 0, (1,0) 1, (2,1) 1, (3,1) 0
  CHECK(r.path_length == 4);
  CHECK(r.per_length() == Approx(0.5));
  const DtwResult two = dtw_distance(cols({{0}, {2}}), cols({{1}}));
  CHECK(two.cumulative == Approx(2.0));
}

TEST_CASE("swept error area of a unit square and of identical paths") {
  CHECK(swept_error_area(cols({{0, 0}, {1, 0}}), cols({{0, 1}, {1, 1}})) == Approx(1.0));
  CHECK(swept_error_area(cols({{0, 0}, {1, 0}, {2, 0}}), cols({{0, 1}, {1, 1}, {2, 2}})) ==
        Approx(1.0 + 1.5));
  CHECK(swept_error_area(cols({{0, 0}, {1, 0}}), cols({{0, 0}, {1, 0}})) == 0.0);
  CHECK_THROWS_AS(swept_error_area(cols({{0}, {1}}), cols({{0}, {1}})), std::invalid_argument);
}

TEST_CASE("discrete Frechet distance") {
  CHECK(frechet_distance(cols({{0, 0}, {1, 0}, {2, 0}}), cols({{0, 1}, {2, 1}})) ==
        Approx(std::sqrt(2.0)));
  CHECK(frechet_distance(cols({{0}, {10}}), cols({{0}, {5}, {10}})) == Approx(5.0));
  CHECK(frechet_distance(cols({{0}, {1}}), cols({{0}, {1}})) == 0.0);
}

TEST_CASE("linear resampling keeps the end points and interpolates") {
  const Eigen::MatrixXd r = resample_linear(cols({{0}, {2}}), 3);
  REQUIRE(r.cols() == 3);
  CHECK(r(0, 0) == 0.0);
  CHECK(r(0, 1) == Approx(1.0));
  CHECK(r(0, 2) == 2.0);
}

TEST_CASE("e_bar with min_speed leaves out the samples at rest") {
  const Eigen::MatrixXd demo = cols({{0, 0}, {1, 0}});
  const Eigen::MatrixXd model = cols({{1, 0}, {0, 1}});
  EbarWeights p;
  // At rest the q term is |w|^2 / eps: the literal mean is dominated by it.
  const double t0 = 0.6 * 1.0 + 0.4 * 1.0 / 1e-4;
  const double t1 = 0.6 + 0.4 * 2.0 / 1.0001;
  CHECK(ebar_mean_of_roots(demo, model, p) == Approx((std::sqrt(t0) + std::sqrt(t1)) / 2));
  p.min_speed = 0.5;
  CHECK(ebar_mean_of_roots(demo, model, p) == Approx(std::sqrt(t1)));
  CHECK(ebar_root_of_mean(demo, model, p) == Approx(std::sqrt(t1)));
}
