// The shortcuts of a merge's checks must decide as the full computation would:
// - a 2-D model evaluated at a static dimension gives the dynamic view's bits;
// - a merge's check finds each point's nearest Gaussian from the one before the merge, and gives
//   the verdicts of a check from scratch;
// - a start whose trajectory failed before is checked at every merge;
// - the point loops give the same results on any number of threads.
// Each has a control that makes the comparison fail.
#include <catch2/catch.hpp>
#include <cstring>

#include "bmds/trainer/check_set.hpp"
#include "bmds/trainer/merge_step.hpp"
#include "bmds/trainer/random.hpp"
#include "support/example_initial_model.hpp"

using namespace bmds::trainer;

namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// A check set drawn from the example's initial model.
StabilityChecker example_checker(const bmds::test::ExampleInitialModel& example) {
  return StabilityChecker(make_check_set(example.initial.model, example.pre, example.aligned,
                                         example.params, 5, 0, false),
                          example.params, example.pre.diag, example.pre.v_max);
}

// Whether the static and the dynamic view give the same bits at `count` random states.
bool static_view_agrees(const bmds::model::PackedView& dynamic,
                        const bmds::model::PackedView& reference, int count) {
  Random rng(3);
  bool agree = true;
  bmds::model::with_static_dim(dynamic, [&](const auto& view) {
    for (int n = 0; n < count; ++n) {
      const double x[2] = {rng.uniform(-60.0, 20.0), rng.uniform(-40.0, 40.0)};
      const auto fixed = bmds::evaluate_centred(view, x);
      const auto free = bmds::evaluate_centred(reference, x);
      agree = agree && same_bits(fixed.velocity[0], free.velocity[0]) &&
              same_bits(fixed.velocity[1], free.velocity[1]) && fixed.region == free.region &&
              fixed.in_domain == free.in_domain;
    }
  });
  return agree;
}

}  // namespace

TEST_CASE("a 2-D model at a static dimension evaluates to the dynamic view's bits") {
  const bmds::test::ExampleInitialModel example;
  const bmds::model::PackedView view = example.initial.model.view();
  REQUIRE(view.dim == 2);
  int dim = 0;
  bmds::model::with_static_dim(view, [&](const auto& v) { dim = std::decay_t<decltype(v)>::Dim; });
  CHECK(dim == 2);  // the static path is the one taken
  CHECK(static_view_agrees(view, view, 20000));
  bmds::model::PackedView other = view;  // the control: a slightly different model
  other.log_delta_k += 1e-9;
  CHECK_FALSE(static_view_agrees(view, other, 20000));
}

TEST_CASE("a merge's check finds the nearest Gaussians and verdicts of a check from scratch") {
  bmds::test::ExampleInitialModel example;
  const Mixture& now = example.initial.model;
  StabilityChecker checker = example_checker(example);
  MeshVerdicts before;
  checker.check_core(now, {}, false, 0, nullptr, nullptr, &before);
  int differing_control = 0;
  for (const int i : {0, 3, now.size() / 2, now.size() - 2}) {
    INFO("merge of G^" << i + 1 << " and G^" << i + 2);
    const Mixture next = example.builder.merge(now, i);
    MergeScope scope{next.packed.children(i), i};
    scope.gaussians.push_back(i);
    if (i > 0) scope.gaussians.push_back(i - 1);
    std::sort(scope.gaussians.begin(), scope.gaussians.end());
    MeshVerdicts incremental, full;
    checker.check_core(next, {}, false, 1000000, &before, &scope, &incremental);
    checker.check_core(next, {}, false, 0, nullptr, nullptr, &full);
    CHECK(incremental.nearest_id == full.nearest_id);
    CHECK(incremental.zone == full.zone);
    CHECK(incremental.failed_count == full.failed_count);
    // The control: told that another Gaussian merged, the shortcut misses where the merged one
    // became the nearest.
    MeshVerdicts wrong;
    MergeScope misled = scope;
    misled.merged = i == 0 ? 1 : 0;
    checker.check_core(next, {}, false, 1000000, &before, &misled, &wrong);
    if (wrong.nearest_id != full.nearest_id) ++differing_control;
  }
  CHECK(differing_control > 0);
}

TEST_CASE("a merge must converge from the starts whose trajectories failed before") {
  bmds::test::ExampleInitialModel example;
  const Mixture& initial = example.initial.model;
  StabilityChecker checker = example_checker(example);
  MergeState now{initial, {}, example.initial.edge, {}};
  checker.check_core(initial, {}, false, 0, nullptr, nullptr, &now.mesh);
  std::vector<Eigen::VectorXd> failed_starts;
  MergeStep step(example.builder, checker, example.pre, example.params, example.initial.e_max,
                 example.initial.checks.d2.failed, failed_starts);
  const int i = initial.size() / 2;
  MergeState next;
  Accuracy error;
  REQUIRE(step.try_merge(now, i, next, error) == Verdict::kAccepted);  // the control
  // Far beyond where the capped speed reaches the target in the checks' time limit.
  failed_starts.push_back(Eigen::VectorXd::Constant(2, 1e6 * example.pre.diag));
  CHECK(step.try_merge(now, i, next, error) == Verdict::kConvergence);
}

TEST_CASE("the checks' point loops give the same results on 1, 2 or 5 threads") {
  bmds::test::ExampleInitialModel example;
  const Mixture& initial = example.initial.model;
  StabilityChecker checker = example_checker(example);
  // A model that fails (b) at many points: one Gaussian's dynamics reversed.
  std::vector<bmds::model::GaussianRecord> gaussians = initial.gaussians;
  gaussians[gaussians.size() / 2].A *= -1.0;
  gaussians[gaussians.size() / 2].B *= -1.0;
  DensityTable training(training_points(example.aligned));
  const Mixture reversed =
      assemble(gaussians, example.params.alpha, training, field_spec(example.params, example.pre));
  const long failures = checker.check_core(reversed, {}, false).b.failed;
  REQUIRE(failures > 10);
  const EdgeVerdicts band = checker.band_points(reversed, 2000);
  MeshVerdicts one_mesh;
  StabilityResult one, one_band;
  BandVerdicts one_stalled;
  for (const int threads : {1, 2, 5}) {
    INFO(threads << " threads");
    checker.set_threads(threads);
    MeshVerdicts mesh;
    const StabilityResult r = checker.check_core(reversed, {}, false, 0, nullptr, nullptr, &mesh);
    StabilityResult g;
    BandVerdicts stalled;
    checker.check_band(reversed, band, g, &stalled);
    if (threads == 1) {
      one = r;
      one_mesh = mesh;
      one_band = g;
      one_stalled = stalled;
      continue;
    }
    CHECK(r.b.checked == one.b.checked);
    CHECK(r.b.failed == one.b.failed);
    CHECK(r.b_rim_points == one.b_rim_points);
    CHECK(r.b_worst == one.b_worst);
    CHECK(r.first_failure == one.first_failure);
    CHECK(mesh.failed == one_mesh.failed);
    CHECK(mesh.zone == one_mesh.zone);
    CHECK(g.edge_points == one_band.edge_points);
    CHECK(g.g_local.failed == one_band.g_local.failed);
    CHECK(stalled.stalled == one_stalled.stalled);
    // Stopping at the budget: the same verdict on either side of it (the budget is the control).
    CHECK_FALSE(checker.check_core(reversed, {}, true, failures - 1).core_passed(failures - 1));
    const StabilityResult at = checker.check_core(reversed, {}, true, failures);
    CHECK(at.b.failed == failures);
  }
}
