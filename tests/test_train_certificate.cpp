// The certificate a trained model file carries (report.certificate, docs/model-format.md):
// Theorem 1's sampled conditions on fresh validation points, with no more (b) exceptions than
// the initial model has on the same points. In d > 2 (the bundled example lifted to 3-D) it
// holds; a model whose dynamics are reversed in one Gaussian fails it.
#include <catch2/catch.hpp>

#include "bmds/trainer/check_set.hpp"
#include "bmds/trainer/example_demonstrations.hpp"
#include "bmds/trainer/initial_model.hpp"
#include "bmds/trainer/train.hpp"
#include "bmds/trainer/validation.hpp"

using namespace bmds::trainer;

namespace {

// The example's 2-D spirals with a third coordinate that falls smoothly to the target's.
Demonstrations lifted_demos() {
  Demonstrations demos = make_example_demonstrations(1, 4);
  for (Demonstration& d : demos) {
    Eigen::MatrixXd pos(3, d.pos.cols());
    pos.topRows(2) = d.pos;
    for (Eigen::Index s = 0; s < d.pos.cols(); ++s) {
      const double r = d.pos.col(s).norm();
      pos(2, s) = 0.02 * r * r;  // 0 at the target (the origin)
    }
    d.pos = pos;
    d.vel.resize(0, 0);  // forward differences
  }
  return demos;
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
  p.b_core = p.alpha;  // the d > 2 defaults train() resolves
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
  const ValidationReport v = validate(reversed, initial.model, pre, aligned, p, warnings, a1_eig);
  ConvergenceResult converged;  // no starts: the convergence part holds
  const CertificateReport c = certify(v, converged);
  INFO("(b) at " << c.b_failed << ", the initial model at " << c.b_allowed);
  CHECK_FALSE(c.holds);
  CHECK(c.b_failed > c.b_allowed);
  CHECK(c.b_new > 0);
  CHECK_THAT(c.reason, Catch::Contains("fails at"));
  // The control: the initial model itself, validated the same way, holds.
  const CertificateReport same =
      certify(validate(initial.model, initial.model, pre, aligned, p, warnings, a1_eig), converged);
  CHECK(same.holds);
  CHECK(same.b_new == 0);
}
