// The certificate a trained model file carries (report.certificate, docs/model-format.md):
// Theorem 1's sampled conditions on fresh validation points, with no more (b) exceptions than
// the initial model has on the same points. In d > 2 (the bundled example lifted to 3-D) it
// holds; a model whose dynamics are reversed in one Gaussian fails it.
#include <catch2/catch.hpp>

#include "bmds/model/condition_b.hpp"
#include "bmds/runtime/evaluate.hpp"
#include "bmds/trainer/check_set.hpp"
#include "bmds/trainer/example_demonstrations.hpp"
#include "bmds/trainer/initial_model.hpp"
#include "bmds/trainer/train.hpp"
#include "bmds/trainer/validation.hpp"
#include "support/example_initial_model.hpp"
#include "support/lifted_example.hpp"

using namespace bmds::trainer;

namespace {

// The example's 2-D spirals with a third coordinate that falls smoothly to the target's.
Demonstrations lifted_demos() {
  return bmds::test::lifted_example([](const Eigen::Vector2d& xy, double, const Eigen::Vector2d&) {
    return 0.02 * xy.squaredNorm();  // 0 at the target (the origin)
  });
}

}  // namespace

TEST_CASE("in 3-D the trained model's certificate holds on fresh points") {
  TrainParameters p;
  p.restarts = 1;
  const TrainingResult result = train(lifted_demos(), p);
  const CertificateReport& c = result.report.certificate;
  INFO("(b) at " << c.b_failed << " validation points, the initial model at " << c.b_allowed
                 << ", new " << c.b_new << "; " << c.reason);
  CHECK(result.model.dim == 3);
  CHECK(c.holds);
  CHECK(c.reason.empty());
  CHECK(c.b_failed <= c.b_allowed);
  CHECK(result.report.validation.counts.b.checked > 1000);
  CHECK(result.model.report["certificate"]["holds"].get<bool>());
}

TEST_CASE("a model with one Gaussian's dynamics reversed fails the certificate") {
  TrainParameters p = TrainParameters{};
  p.smooth_field = false;  // the paper's field: (b) read in Eq. 10's regions
  p.b_core = p.alpha;      // the d > 2 defaults train() resolves
  p.context_keys = false;
  const Demonstrations demos = lifted_demos();
  const PreprocessedDemos pre = preprocess(demos, p);
  const AlignedDemos aligned = align(pre, p.num_samples);
  MixtureBuilder builder(pre, aligned, p);
  const InitialModel initial = build_initial_model(builder, p, {});
  std::vector<bmds::model::GaussianRecord> gaussians = initial.model.gaussians;
  bmds::model::GaussianRecord& g = gaussians[gaussians.size() / 2];
  g.A = -g.A;
  g.B = -g.B;
  DensityTable training(training_points(aligned));
  const Mixture reversed = assemble(gaussians, p.alpha, training);
  std::vector<std::string> warnings;
  double a1_eig = 0.0;
  Eigen::MatrixXd missed;
  const ValidationReport v =
      validate(reversed, initial.model, pre, aligned, p, 0, warnings, a1_eig, missed);
  ConvergenceResult converged;  // no starts: the convergence part holds
  const CertificateReport c = certify(v, converged);
  INFO("(b) at " << c.b_failed << ", the initial model at " << c.b_allowed);
  CHECK_FALSE(c.holds);
  CHECK(c.b_failed > c.b_allowed);
  CHECK(c.b_new > 0);
  CHECK(missed.cols() == c.b_new);  // the points a validation round adds to the checks
  CHECK_THAT(c.reason, Catch::Contains("fails at"));
  // The control: the initial model itself, validated the same way, holds.
  const CertificateReport same =
      certify(validate(initial.model, initial.model, pre, aligned, p, 0, warnings, a1_eig, missed),
              converged);
  CHECK(same.holds);
  CHECK(same.b_new == 0);
}

TEST_CASE("smooth field (b): the blend's reading or every contributing subregion's own") {
  // The bundled example's initial model under the smooth field: its G^1 carries a large B^1
  // (it cancels the whole blend at the target), so Omega^1's pair fails its own (b) near the
  // target where the blend passes Omega^1's. Either reading holding is what (b) asks.
  const bmds::test::ExampleInitialModel example;  // the default field: smooth
  const auto& [p, pre, aligned, builder, initial] = example;
  const bmds::model::PackedView view = initial.model.view();
  StabilityChecker checker(make_check_set(initial.model, pre, aligned, p, 11, 0, false), p,
                           pre.diag, pre.v_max);
  const Eigen::MatrixXd& points = checker.check_set().points;
  long in_domain = 0, blend_fails = 0, pair_fails = 0, both_fail = 0, field_fails = 0;
  std::vector<double> log_n(static_cast<size_t>(view.num_gaussians));
  const auto fails = [](const auto& b) { return !(b.value > 1e-9 * b.scale); };
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::VectorXd x = points.col(i);
    for (int k = 0; k < view.num_gaussians; ++k)
      log_n[static_cast<size_t>(k)] = bmds::log_density(view, k, x.data());
    const auto e = bmds::evaluate_with_log_densities(view, x.data(), log_n.data());
    if (!e.in_domain || x.norm() < 1e-9 * pre.diag) continue;
    ++in_domain;
    const bool blend =
        fails(bmds::model::condition_b(view, bmds::subregion_of(e), x.data(), e.velocity.data()));
    bool pair = false;
    const int nearest = bmds::nearest_gaussian(log_n.data(), view.num_gaussians);
    bmds::detail::for_each_share(
        view, x.data(), log_n.data(), nearest, [&](bmds::Subregion r, double) {
          double f[bmds::kMaxDim];
          bmds::region_velocity(view, r, x.data(), log_n.data(), f);
          pair = pair || fails(bmds::model::condition_b(view, r, x.data(), f));
        });
    const bool field = fails(bmds::model::field_condition_b(view, x.data(), log_n.data(), e, 1e-9));
    blend_fails += blend;
    pair_fails += pair;
    both_fail += blend && pair;
    field_fails += field;
    CHECK(field == (blend && pair));
  }
  INFO(in_domain << " points of D: the blend's reading fails at " << blend_fails
                 << ", a subregion's own at " << pair_fails << ", both at " << both_fail);
  CHECK(in_domain > 1000);
  CHECK(pair_fails > 0);  // the control: the per-subregion reading alone would fail here
  CHECK(field_fails == both_fail);
  CHECK(field_fails == 0);
}
