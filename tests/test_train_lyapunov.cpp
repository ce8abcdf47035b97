// The trainer's Lyapunov function for the smooth field (--lyapunov): P is learned so that the
// demonstrations climb V = xi^T P xi less often than |xi|^2, and a model trained with it carries
// P, holds its certificate and is refused without the smooth field.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "bmds/model/input_error.hpp"
#include "bmds/trainer/example_demonstrations.hpp"
#include "bmds/trainer/lyapunov.hpp"
#include "bmds/trainer/train.hpp"
#include "bmds/trainer/training_data.hpp"
#include "support/lifted_example.hpp"

using namespace bmds::trainer;

namespace {

// The example's spirals with a third coordinate that first rises, then falls to the target:
// along it the demos climb |xi|^2 for a while.
Demonstrations climbing_demos() {
  return bmds::test::lifted_example(
      [](const Eigen::Vector2d&, double u, const Eigen::Vector2d& start) {
        return 3.0 * u * (1.0 - u) * start.norm();
      });
}

}  // namespace

TEST_CASE("the learned P is a norm the demonstrations climb less often than |xi|^2") {
  TrainParameters p;
  const PreprocessedDemos pre = preprocess(climbing_demos(), p);
  const Eigen::MatrixXd P = learn_lyapunov(pre);
  REQUIRE(P.rows() == 3);
  CHECK(P == P.transpose());
  CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues().minCoeff() >= 1e-3);
  const double identity = lyapunov_ascent_fraction(pre, Eigen::MatrixXd::Identity(3, 3));
  const double learned = lyapunov_ascent_fraction(pre, P);
  INFO("fraction of moving samples climbing V: |xi|^2 " << identity << ", learned " << learned);
  CHECK(identity > 0.1);  // the control: these demos do climb |xi|^2
  CHECK(learned < 0.5 * identity);
}

TEST_CASE("a model trained with --lyapunov carries P and holds its certificate") {
  TrainParameters p;
  p.smooth_field = true;
  p.lyapunov = true;
  const TrainingResult result = train(make_example_demonstrations(1), p);
  CHECK(result.model.field.lyapunov.rows() == 2);
  CHECK(result.model.field.descent_rate > 0.0);
  CHECK(result.report.certificate.holds);
  CHECK(result.report.convergence.converged == result.report.convergence.starts);
  p.smooth_field = false;  // the paper's field has no such term
  CHECK_THROWS_AS(train(make_example_demonstrations(1), p), bmds::model::InputError);
}
