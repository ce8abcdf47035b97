// The smooth field made to descend a Lyapunov function V = xi^T P xi (runtime:
// descend_lyapunov): on a two-Gaussian model whose upstream Gaussian drives away from the
// target, the band's blend has a spurious equilibrium (the control); with P, (P xi) . f stays
// below -sigma |P xi| everywhere, the equilibrium is gone, every trajectory converges and the
// field stays continuous. The model file carries P and refuses a bad one by name; the generated
// headers of a model trained with P evaluate it as the trainer's view does.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "bmds/model/field_digest.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/runtime/evaluate.hpp"
#include "example_lyapunov_double.hpp"
#include "example_lyapunov_float.hpp"
#include "support/state_samples.hpp"

namespace {

using bmds::model::GaussianRecord;
using bmds::model::ModelFile;
using State = bmds::StateVector<double, Eigen::Dynamic>;

GaussianRecord gaussian(const Eigen::Vector2d& mu, const Eigen::Matrix2d& a,
                        const Eigen::Vector2d& b, const Eigen::Vector2d& normal) {
  GaussianRecord g;
  g.mu.resize(4);
  g.mu << mu, a * mu + b;
  g.sigma = Eigen::Matrix4d::Identity();
  g.sigma.topLeftCorner(2, 2) *= 0.05;
  g.A = a;
  g.B = b;
  g.v = normal;
  g.first_sample = g.last_sample = 1;
  return g;
}

// G^1 at the target with A^1 = -I; G^2 at (1, 0) drives along +x, away from the target.
ModelFile runaway_model() {
  ModelFile m;
  m.dim = 2;
  m.target = Eigen::Vector2d::Zero();
  m.delta = 0.05;
  m.gaussians = {gaussian({0, 0}, -Eigen::Matrix2d::Identity(), {0, 0}, {-1, 0}),
                 gaussian({1, 0}, Eigen::Matrix2d::Zero(), {1, 0}, {-1, 0})};
  m.field.smooth = true;
  m.field.band_width = 8.0;
  m.field.plane_softness = 1.0;
  return m;
}

ModelFile with_lyapunov(ModelFile m) {
  m.field.lyapunov = Eigen::Matrix2d::Identity();
  m.field.descent_rate = 0.1;
  m.field.descent_radius = 0.05;
  return m;
}

Eigen::Vector2d velocity(const bmds::model::PackedModel& packed, const Eigen::Vector2d& x) {
  const auto e = bmds::evaluate(packed.view(), State(Eigen::VectorXd(x)));
  REQUIRE(e.status == bmds::Status::kOk);
  return {e.velocity[0], e.velocity[1]};
}

// The first x > 1 on the +x axis where f_x turns from positive to negative (0: none).
double equilibrium_on_axis(const bmds::model::PackedModel& packed) {
  double previous = velocity(packed, {1.0, 0.0}).x();
  for (double x = 1.001; x < 20.0; x += 0.001) {
    const double fx = velocity(packed, {x, 0.0}).x();
    if (previous > 0.0 && fx <= 0.0) return x;
    previous = fx;
  }
  return 0.0;
}

bool converges(const bmds::model::PackedModel& packed, Eigen::Vector2d x) {
  for (int step = 0; step < 200000; ++step) {
    if (x.norm() < 1e-3) return true;
    x += 1e-3 * velocity(packed, x);
  }
  return false;
}

}  // namespace

TEST_CASE("descending V removes the band's spurious equilibrium; every start converges") {
  const auto plain = bmds::model::pack_model(runaway_model());
  const auto descending = bmds::model::pack_model(with_lyapunov(runaway_model()));
  const double stuck = equilibrium_on_axis(plain);
  INFO("the plain blend's equilibrium on the axis at x = " << stuck);
  REQUIRE(stuck > 1.0);  // the control: f_D and A^1 xi cancel in the band
  CHECK_FALSE(converges(plain, {1.2, 0.0}));
  CHECK(equilibrium_on_axis(descending) == 0.0);

  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int starts = 0, converged = 0;
  double worst = -1e300;  // largest (P x . f + sigma |P x|), P = I: must stay <= 0
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector2d x(20 * unit(rng), 20 * unit(rng));
    const Eigen::Vector2d f = velocity(descending, x);
    const double sigma = 0.1 * std::min(1.0, x.norm() / 0.05);
    worst = std::max(worst, (x.dot(f) + sigma * x.norm()) / x.norm());
    if (n % 400 == 0) {
      ++starts;
      converged += converges(descending, x);
    }
  }
  CHECK(worst <= 1e-12);
  CHECK(converged == starts);
}

TEST_CASE("descending V keeps the smooth field continuous and leaves descending flow alone") {
  const auto plain = bmds::model::pack_model(runaway_model());
  const auto descending = bmds::model::pack_model(with_lyapunov(runaway_model()));
  double jump = 0.0, changed_where_descending = 0.0;
  for (double t = -3.0; t < 3.0; t += 1e-4) {  // a line through both Gaussians and the band
    const Eigen::Vector2d x(t, 0.3 + 0.1 * t), next(t + 1e-4, 0.3 + 0.1 * (t + 1e-4));
    jump = std::max(jump, (velocity(descending, next) - velocity(descending, x)).norm());
    const Eigen::Vector2d f = velocity(plain, x);
    if (x.dot(f) + 0.1 * x.norm() < 0.0)  // already descends fast enough: untouched, bit for bit
      changed_where_descending =
          std::max(changed_where_descending, (velocity(descending, x) - f).norm());
  }
  CHECK(jump < 1e-2);  // peak speed ~1: a continuous field moves by about |grad f| h
  CHECK(changed_where_descending == 0.0);
}

TEST_CASE("a model file carries P and names a bad one") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "bmds_lyapunov_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "m.json").string();
  ModelFile m = with_lyapunov(runaway_model());
  m.field.lyapunov << 2.0, 0.5, 0.5, 1.0;
  bmds::model::write_model_file(path, m);
  const ModelFile back = bmds::model::read_model_file(path);
  CHECK(back.field.lyapunov == m.field.lyapunov);
  CHECK(back.field.descent_rate == m.field.descent_rate);
  CHECK(back.field.descent_radius == m.field.descent_radius);
  CHECK(bmds::model::field_digest(back) != bmds::model::field_digest(runaway_model()));

  const auto refused = [&](ModelFile bad, const std::string& field) {
    bmds::model::write_model_file(path, bad);
    CHECK_THROWS_WITH(bmds::model::read_model_file(path), Catch::Contains(field));
  };
  ModelFile bad = m;
  bad.field.lyapunov(0, 1) = 0.25;  // not symmetric
  refused(bad, "field.lyapunov.P");
  bad = m;
  bad.field.lyapunov(1, 1) = -1.0;  // not positive definite
  refused(bad, "field.lyapunov.P");
  bad = m;
  bad.field.descent_rate = 0.0;
  refused(bad, "field.lyapunov.descent_rate");
  bad = m;
  bad.field.smooth = false;  // the paper's field has no such term
  bad.field.band_width = bad.field.plane_softness = 0.0;
  refused(bad, "field.lyapunov");
  std::filesystem::remove_all(dir);
}

TEST_CASE("the generated headers of a model with P: the trainer view's bits, and they descend V") {
  const ModelFile m =
      bmds::model::read_model_file(std::string(BMDS_TEST_DATA_DIR) + "/example_lyapunov.json");
  REQUIRE(m.field.lyapunov.rows() == 2);
  REQUIRE(examplelyap::kModel.lyapunov != nullptr);
  const auto packed = bmds::model::pack_model(m);
  ModelFile without = m;
  without.field.lyapunov.resize(0, 0);
  const auto plain = bmds::model::pack_model(without);
  const Eigen::Matrix2d P = m.field.lyapunov;
  int mismatches = 0, climbing = 0, plain_too_slow = 0;
  double worst = -1e300, worst_float = -1e300;  // (P x . f + sigma |P x|) / |P x|: <= 0
  for (const auto& state : bmds::test::sample_states(m, 20000, 17, 1e6)) {
    const Eigen::Vector2d x = state;
    const auto header = examplelyap::evaluate(examplelyap::State(x));
    const auto view = bmds::evaluate(packed.view(), State(Eigen::VectorXd(x)));
    mismatches += header.velocity[0] != view.velocity[0] || header.velocity[1] != view.velocity[1];
    const Eigen::Vector2d centred = x - m.target, g = P * centred;
    if (!(g.norm() > 1e-9 * m.field.descent_radius)) continue;
    const double sigma =
        m.field.descent_rate * std::min(1.0, std::sqrt(centred.dot(g)) / m.field.descent_radius);
    const Eigen::Vector2d f(header.velocity[0], header.velocity[1]);
    const auto single = examplelyapf::evaluate(examplelyapf::State(x.cast<float>()));
    const Eigen::Vector2d ff(single.velocity[0], single.velocity[1]);
    climbing += !(g.dot(f) < 0.0);  // the cap rescales f by a positive factor: V still falls
    if (!(f.norm() < 0.999 * m.field.speed_cap)) continue;  // uncapped: the least descent
    worst = std::max(worst, (g.dot(f) + sigma * g.norm()) / (sigma * g.norm()));
    worst_float = std::max(worst_float, (g.dot(ff) + sigma * g.norm()) / (sigma * g.norm()));
    const auto p = bmds::evaluate(plain.view(), State(Eigen::VectorXd(x)));
    plain_too_slow += g.dot(Eigen::Vector2d(p.velocity[0], p.velocity[1])) + sigma * g.norm() > 0;
  }
  CHECK(mismatches == 0);
  CHECK(climbing == 0);
  CHECK(worst <= 1e-9);        // relative to the least descent: rounding only
  CHECK(worst_float <= 1e-2);  // float's rounding of the same arithmetic
  CHECK(plain_too_slow > 0);   // the control: without P the same field does not descend so
}
