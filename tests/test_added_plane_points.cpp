// Plane points added to a check set (StabilityChecker::add_plane_points): where a denser set
// found (c) failing, every plane is then also checked at those points, projected onto it. The
// bundled example's initial model with one Gaussian's dynamics reversed fails (c) on its plane;
// a check of a plane far from it does not see that, until the failures are added.
#include <catch2/catch.hpp>

#include "bmds/trainer/accuracy.hpp"
#include "bmds/trainer/check_set.hpp"
#include "support/example_initial_model.hpp"

using namespace bmds::trainer;

TEST_CASE("(c) failures that a denser set found are checked on every plane once added") {
  const bmds::test::ExampleInitialModel example;
  const auto& [p, pre, aligned, builder, initial] = example;
  std::vector<bmds::model::GaussianRecord> gaussians = initial.model.gaussians;
  const int k = static_cast<int>(gaussians.size()) / 2;
  gaussians[static_cast<size_t>(k)].A *= -1.0;  // its pair now drives back across Phi^k
  gaussians[static_cast<size_t>(k)].B *= -1.0;
  DensityTable training(training_points(aligned));
  const Mixture reversed = assemble(gaussians, p.alpha, training, field_spec(p, pre));

  const StabilityChecker dense(make_check_set(initial.model, pre, aligned, p, 5, 0, false), p,
                               pre.diag, pre.v_max);
  const std::vector<Eigen::VectorXd> found = dense.failing_plane_points(reversed);
  REQUIRE_FALSE(found.empty());

  // A merge checks the planes next to it only: here Phi^2, whose pair the reversal leaves alone.
  StabilityChecker merges(make_check_set(initial.model, pre, aligned, p, 6, 0, false), p, pre.diag,
                          pre.v_max);
  const std::vector<int> far_plane{1};
  REQUIRE(k > 2);
  CHECK(merges.check_core(reversed, far_plane, false, 1000000).c.failed == 0);  // the control
  merges.add_plane_points(found);
  CHECK(merges.added_plane_points() == static_cast<long>(found.size()));
  const StabilityResult now = merges.check_core(reversed, far_plane, false, 1000000);
  CHECK(now.c.failed >= static_cast<long>(found.size()));
  CHECK(now.c_failed_planes == std::vector<int>{k});
  // The model as built passes at them: they fail where the reversed dynamics are.
  CHECK(merges.failing_plane_points(initial.model).empty());
}
