#include <catch2/catch.hpp>
#include <cmath>

#include "bmds/evaluation/bm_model.hpp"
#include "bmds/evaluation/gmr_em.hpp"
#include "bmds/evaluation/lasa.hpp"
#include "bmds/evaluation/verifier.hpp"
#include "support/lasa.hpp"

using namespace bmds::evaluation;

namespace {

// A one-Gaussian BM model: f = A (xi - target) + B inside D (delta tiny: D covers the box),
// A (xi - target) outside.
bmds::model::ModelFile one_gaussian_model(const Eigen::Matrix2d& a, const Eigen::Vector2d& b) {
  bmds::model::ModelFile m;
  m.dim = 2;
  m.target = Eigen::Vector2d(1.0, -2.0);
  m.delta = 1e-300;
  bmds::model::GaussianRecord g;
  g.mu = Eigen::VectorXd::Zero(4);
  g.mu[0] = -4.0;
  g.mu[1] = 3.0;
  g.sigma = 25.0 * Eigen::MatrixXd::Identity(4, 4);
  g.A = a;
  g.B = b;
  g.v = Eigen::Vector2d(1.0, 0.0);
  m.gaussians.push_back(g);
  return m;
}

VerifyOptions options_for(const bmds::model::ModelFile& m) {
  VerifyOptions o;
  o.box = enlarge(model_box(m), 0.5);
  o.box.min -= Eigen::Vector2d(5, 5);  // the Gaussian-extent box of one Gaussian is thin
  o.box.max += Eigen::Vector2d(5, 5);
  o.target = m.target;
  o.dt_s = 0.01;
  o.time_limit_s = 20.0;
  o.fine_grid = 0;
  o.random_starts = 32;
  o.seed = 3;
  return o;
}

// The Hopf normal form around c: r' = r (1 - r^2), theta' = 1: a stable limit cycle of radius 1.
class HopfCycle final : public MotionModel {
 public:
  std::string name() const override { return "hopf"; }
  int dim() const override { return 2; }
  int num_parameters() const override { return 0; }
  int size() const override { return 0; }
  Eigen::VectorXd velocity(const Eigen::VectorXd& xi) const override {
    const Eigen::Vector2d p = xi - Eigen::Vector2d(3.0, 3.0);
    const double r2 = p.squaredNorm();
    return Eigen::Vector2d(p.x() * (1 - r2) - p.y(), p.y() * (1 - r2) + p.x());
  }
};

}  // namespace

TEST_CASE("verifier passes a stable model and reports the slowest start") {
  const auto file = one_gaussian_model(-Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  const BmModel model(file);
  const VerifyOptions o = options_for(file);
  INFO("seed " << o.seed);
  const VerifyReport r = verify(model, o);
  INFO(format_report(r, o));
  CHECK(r.passed());
  CHECK(r.total() == 16 * 16 + 32);
  CHECK(r.findings.empty());
  REQUIRE(r.sets.size() == 2);
  // |x(t)| = |x0| e^-t: the slowest start is the corner farthest from the target.
  CHECK(r.sets[0].slowest_s > 0.0);
}

TEST_CASE("verifier flags a spurious attractor and locates it") {
  // f = -(xi - target) + (3, 0) inside D: an attractor at target + (3, 0).
  const auto file = one_gaussian_model(-Eigen::Matrix2d::Identity(), Eigen::Vector2d(3.0, 0.0));
  const BmModel model(file);
  const VerifyOptions o = options_for(file);
  INFO("seed " << o.seed);
  const VerifyReport r = verify(model, o);
  INFO(format_report(r, o));
  CHECK_FALSE(r.passed());
  REQUIRE(r.findings.size() == 1);
  CHECK(r.findings[0].kind == Finding::Kind::kSpuriousAttractor);
  CHECK((r.findings[0].location - Eigen::Vector2d(4.0, -2.0)).norm() < 0.05);
  CHECK(r.findings[0].starts == r.total());
}

TEST_CASE("verifier flags a limit cycle with its centre and radius") {
  const HopfCycle model;
  VerifyOptions o;
  o.box = Box{Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(6.0, 6.0)};
  o.target = Eigen::Vector2d(3.0, 3.0);  // an unstable focus: nothing but the centre converges
  o.dt_s = 0.01;
  o.time_limit_s = 30.0;
  o.coarse_grid = 4;
  o.fine_grid = 0;
  o.random_starts = 0;
  const VerifyReport r = verify(model, o);
  INFO(format_report(r, o));
  CHECK_FALSE(r.passed());
  REQUIRE_FALSE(r.findings.empty());
  CHECK(r.findings[0].kind == Finding::Kind::kLimitCycle);
  CHECK((r.findings[0].location - o.target).norm() < 0.1);
  CHECK(r.findings[0].radius == Approx(1.0).epsilon(0.05));
}

TEST_CASE("verifier flags divergence") {
  const auto file = one_gaussian_model(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  const BmModel model(file);
  const VerifyOptions o = options_for(file);
  const VerifyReport r = verify(model, o);
  CHECK(r.converged() == 0);
  REQUIRE_FALSE(r.findings.empty());
  CHECK(r.findings[0].kind == Finding::Kind::kDiverged);
}

TEST_CASE("verifier flags GMR-EM on a curved LASA shape") {
  const auto sshape = bmds::test::lasa_shape_or_skip("Sshape");
  if (!sshape) return;
  const auto demos = subsample(read_lasa_mat(*sshape), 4);
  GmrEmOptions g;
  g.num_gaussians = 6;
  g.seed = 1;
  INFO("seed " << g.seed);
  const GmrEm model(demos, Eigen::Vector2d::Zero(), g);
  VerifyOptions o;
  o.box = enlarge(demos_box(demos), 0.5);
  o.target = Eigen::Vector2d::Zero();
  o.dt_s = 0.02;
  o.time_limit_s = 30.0;
  o.fine_grid = 0;
  o.random_starts = 0;
  const VerifyReport r = verify(model, o);
  INFO(format_report(r, o));
  CHECK_FALSE(r.passed());
  CHECK_FALSE(r.findings.empty());
}

namespace {
// xi_dot = -(xi - c) in d dimensions.
class LinearSink final : public MotionModel {
 public:
  explicit LinearSink(Eigen::VectorXd c) : c_(std::move(c)) {}
  std::string name() const override { return "sink"; }
  int dim() const override { return static_cast<int>(c_.size()); }
  int num_parameters() const override { return 0; }
  int size() const override { return 0; }
  Eigen::VectorXd velocity(const Eigen::VectorXd& xi) const override { return c_ - xi; }

 private:
  Eigen::VectorXd c_;
};
}  // namespace

TEST_CASE("verifier in d > 2 uses random starts only") {
  const LinearSink sink(Eigen::Vector3d(1.0, 2.0, 3.0));
  VerifyOptions o;
  o.box = Box{Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5)};
  o.target = Eigen::Vector3d(1.0, 2.0, 3.0);
  o.random_starts = 50;
  o.seed = 9;
  INFO("seed " << o.seed);
  const VerifyReport r = verify(sink, o);
  REQUIRE(r.sets.size() == 1);
  CHECK(r.total() == 50);
  CHECK(r.passed());
  // Converging to a different point than the target is a spurious attractor.
  o.target = Eigen::Vector3d::Zero();
  const VerifyReport bad = verify(sink, o);
  CHECK(bad.converged() == 0);
  REQUIRE(bad.findings.size() == 1);
  CHECK((bad.findings[0].location - Eigen::Vector3d(1.0, 2.0, 3.0)).norm() < 0.05);
}

TEST_CASE("model_box prefers the trainer's report box over the Gaussians' extent") {
  auto file = one_gaussian_model(-Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  const Box from_mu = model_box(file);
  CHECK(from_mu.min == Eigen::Vector2d(-3.0, -2.0));  // mu_x + target and the target
  CHECK(from_mu.max == Eigen::Vector2d(1.0, 1.0));
  file.report["box_min"] = {-10.0, -20.0};
  file.report["box_max"] = {10.0, 20.0};
  const Box from_report = model_box(file);
  CHECK(from_report.min == Eigen::Vector2d(-10.0, -20.0));
  const Box big = enlarge(from_report, 0.5);
  CHECK(big.max == Eigen::Vector2d(15.0, 30.0));
}
