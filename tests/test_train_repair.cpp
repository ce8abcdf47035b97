// The repair of an initial model that fails Theorem 1's checks (docs/interpretation.md,
// "Repairing the initial model"): the bundled example with 2 demonstrations and seed 15 builds
// an initial model that violates (b) at more than 1% of the check points. With the repair it
// trains (the report says what was changed) and its trajectories converge; without it
// (the paper's behaviour) or with a repair that changes nothing, training is refused with the
// condition named.
#include <catch2/catch.hpp>
#include <cmath>

#include "bmds/trainer/example_demonstrations.hpp"
#include "bmds/trainer/parameters.hpp"
#include "bmds/trainer/train.hpp"
#include "support/trajectories.hpp"

using namespace bmds::trainer;

namespace {

// The example's seed 15 with 2 demos: 20 of 1561 check points fail (b) in the initial model.
Demonstrations failing_demos() {
  return make_example_demonstrations(15, 2);
}

std::vector<Eigen::VectorXd> grid_and_demo_starts(const Demonstrations& demos, double& diag) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  std::vector<Eigen::VectorXd> starts;
  for (const Demonstration& d : demos) {
    lo = lo.cwiseMin(d.pos.rowwise().minCoeff());
    hi = hi.cwiseMax(d.pos.rowwise().maxCoeff());
    starts.push_back(d.pos.col(0));
  }
  const Eigen::Vector2d centre = 0.5 * (lo + hi), half = 0.75 * (hi - lo);
  for (const Eigen::VectorXd& s : bmds::test::grid_starts(centre - half, centre + half, 16)) {
    starts.push_back(s);
  }
  diag = (hi - lo).norm();
  return starts;
}

}  // namespace

TEST_CASE("an initial model that fails (b) is repaired: training succeeds and says what changed") {
  TrainParameters p;
  p.restarts = 1;
  const Demonstrations demos = failing_demos();
  const TrainingResult result = train(demos, p);
  const TrainingReport& r = result.report;
  const RepairReport& repair = r.repair;
  INFO(repair.failure);
  CHECK(repair.rounds >= 1);
  CHECK(repair.b.failed * 100 > repair.b.checked);  // as built: over the 1% tolerance
  CHECK_THAT(repair.failure, Catch::Contains("fails the stability conditions"));
  REQUIRE_FALSE(repair.gaussians.empty());
  for (const RepairedGaussian& g : repair.gaussians) {
    CHECK(g.rho_x_scale >= p.repair_factor);
    CHECK(g.first_sample <= g.last_sample);
  }
  // The repaired model passed the gate, and the final one holds on fresh points.
  CHECK(r.initial_checks.b.failed * 100 <= r.initial_checks.b.checked);
  CHECK(r.initial_checks.c.failed == 0);
  CHECK(r.validation.a);
  CHECK(r.validation.e);
  CHECK(r.validation.counts.c.failed == 0);
  CHECK(r.validation.counts.b.failed * 100 <= r.validation.counts.b.checked);
  CHECK(r.convergence.converged == r.convergence.starts);
  CHECK(result.model.report["repair"]["rounds"].get<int>() == repair.rounds);
  // Independently of the trainer's own check: trajectories from a 16 x 16 grid over the box
  // x 1.5 and the demo starts converge.
  double diag = 0.0;
  const auto starts = grid_and_demo_starts(demos, diag);
  const auto roll = bmds::test::rollouts(result.model, starts, 0.01 * diag, 0.002, 60.0);
  CHECK(roll.converged == roll.starts);
}

TEST_CASE("without the repair (the paper's behaviour) the same demonstrations are refused") {
  TrainParameters p;
  p.restarts = 1;
  p.repair = false;
  CHECK_THROWS_WITH(train(failing_demos(), p),
                    Catch::Contains("the initial model fails the stability conditions") &&
                        Catch::Contains("check points fail (b)") && !Catch::Contains("repair"));
}

TEST_CASE("a repair that changes nothing ends in a refusal naming the condition and the try") {
  TrainParameters p;
  p.restarts = 1;
  p.repair_factor = 1.0;  // every round rebuilds the same model
  p.repair_rounds = 2;
  CHECK_THROWS_WITH(train(failing_demos(), p),
                    Catch::Contains("check points fail (b)") &&
                        Catch::Contains("The repair did not help: 2 round(s) raised") &&
                        Catch::Contains("as built,") && Catch::Contains("failed (b)"));
}

TEST_CASE("a model whose initial model passes is not repaired") {
  TrainParameters p;
  p.restarts = 1;
  const TrainingResult result = train(make_example_demonstrations(1), p);
  CHECK(result.report.repair.rounds == 0);
  CHECK(result.report.repair.failure.empty());
  CHECK(result.report.repair.gaussians.empty());
}

TEST_CASE("repair parameters out of range are refused with the field named") {
  TrainParameters p;
  CHECK_NOTHROW(check_parameters(p));  // the defaults pass
  p.repair_rounds = -1;
  CHECK_THROWS_WITH(check_parameters(p),
                    Catch::Contains("repair_rounds") && Catch::Contains("must lie in [0, 50]"));
  p = TrainParameters{};
  p.repair_factor = 0.5;  // would lower the regularization
  CHECK_THROWS_WITH(check_parameters(p), Catch::Contains("repair_factor"));
  p.repair_factor = std::nan("");
  CHECK_THROWS_WITH(check_parameters(p), Catch::Contains("repair_factor"));
  p.repair_factor = 1.0;  // the bounds themselves are accepted
  p.repair_rounds = 50;
  CHECK_NOTHROW(check_parameters(p));
}
