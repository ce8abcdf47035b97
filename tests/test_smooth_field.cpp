// The continuous field (FieldForm::kSmooth) of the runtime on a fixture chain and on a small
// tree: no jumps between neighbouring states where the paper's field jumps, the speed cap
// everywhere, the fallback below the band, blend weights that sum to one, the tree's branches.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>

#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/runtime/evaluate.hpp"

namespace {

using bmds::model::FieldSpec;
using bmds::model::ModelFile;
using State = bmds::StateVector<double, Eigen::Dynamic>;

ModelFile fixture() {
  return bmds::model::read_model_file(std::string(BMDS_TEST_DATA_DIR) + "/chain_d2_k8.json");
}

Eigen::VectorXd velocity(const bmds::model::PackedModel& packed, const Eigen::VectorXd& x) {
  const auto e = bmds::evaluate(packed.view(), State(x));
  REQUIRE(e.status == bmds::Status::kOk);
  return Eigen::Map<const Eigen::VectorXd>(e.velocity.data(), x.size());
}

struct Extent {
  Eigen::VectorXd lo, hi;
  double length = 0, peak = 0;  ///< box diagonal, largest |mu_v^k|
};

// The Gaussians' box (original coordinates) grown to x3, and the model's speed scale.
Extent extent_of(const ModelFile& m) {
  Extent e{m.target, m.target};
  for (const auto& g : m.gaussians) {
    e.lo = e.lo.cwiseMin(g.mu.head(m.dim) + m.target);
    e.hi = e.hi.cwiseMax(g.mu.head(m.dim) + m.target);
    e.peak = std::max(e.peak, g.mu.tail(m.dim).norm());
  }
  e.length = (e.hi - e.lo).norm();
  const Eigen::VectorXd grow = e.hi - e.lo;
  e.lo -= grow;
  e.hi += grow;
  return e;
}

// Largest |f(x + h u) - f(x)| over lines across the box, h = 1e-4 L, relative to the peak.
double largest_jump(const bmds::model::PackedModel& packed, const Extent& e, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 1e-4 * e.length;
  double worst = 0.0;
  for (int line = 0; line < 24; ++line) {
    Eigen::VectorXd a(2), b(2);
    for (int i = 0; i < 2; ++i) {
      a[i] = e.lo[i] + unit(rng) * (e.hi[i] - e.lo[i]);
      b[i] = e.lo[i] + unit(rng) * (e.hi[i] - e.lo[i]);
    }
    const Eigen::VectorXd step = (b - a).normalized() * h;
    const int steps = static_cast<int>((b - a).norm() / h);
    Eigen::VectorXd x = a, f = velocity(packed, x);
    for (int s = 0; s < steps; ++s) {
      x += step;
      const Eigen::VectorXd next = velocity(packed, x);
      worst = std::max(worst, (next - f).norm() / e.peak);
      f = next;
    }
  }
  return worst;
}

FieldSpec smooth(double band, double softness, double cap) {
  FieldSpec f;
  f.smooth = true;
  f.band_width = band;
  f.plane_softness = softness;
  f.speed_cap = cap;
  return f;
}

}  // namespace

TEST_CASE("the smooth field has no jumps where the paper's field jumps") {
  ModelFile m = fixture();
  const Extent e = extent_of(m);
  const double paper = largest_jump(bmds::model::pack_model(m), e, 5);
  m.field = smooth(8.0, 1.0, 1.2 * e.peak);
  const double blended = largest_jump(bmds::model::pack_model(m), e, 5);
  INFO("largest jump between states 1e-4 L apart, x peak: paper " << paper << ", smooth "
                                                                  << blended);
  CHECK(paper > 0.5);  // the control: the same probe finds the paper field's switches
  CHECK(blended < 0.05);
}

TEST_CASE("the smooth field never exceeds its speed cap, and without a cap it would") {
  ModelFile m = fixture();
  const Extent e = extent_of(m);
  const double cap = 1.2 * e.peak;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double capped = 0.0, uncapped = 0.0;
  m.field = smooth(8.0, 1.0, cap);
  const auto with_cap = bmds::model::pack_model(m);
  m.field.speed_cap = 0.0;
  const auto without_cap = bmds::model::pack_model(m);
  for (int n = 0; n < 20000; ++n) {
    Eigen::VectorXd x(2);
    const double scale = std::pow(10.0, 6.0 * std::abs(unit(rng)));  // out to 1e6 L
    for (int i = 0; i < 2; ++i) x[i] = m.target[i] + scale * e.length * unit(rng);
    capped = std::max(capped, velocity(with_cap, x).norm());
    uncapped = std::max(uncapped, velocity(without_cap, x).norm());
  }
  CHECK(capped <= cap * (1 + 1e-14));
  CHECK(uncapped > 10 * cap);  // the control
}

TEST_CASE("below the band the smooth field is the paper's fallback A^1 xi, bit for bit") {
  ModelFile m = fixture();
  m.field = smooth(4.0, 1.0, 0.0);
  const auto packed = bmds::model::pack_model(m);
  const auto view = packed.view();
  int outside = 0;
  for (double r : {5.0, 20.0, 1e3, 1e9}) {
    for (double angle = 0.0; angle < 6.28; angle += 0.5) {
      const Eigen::Vector2d xi =
          Eigen::Vector2d(r * std::cos(angle), r * std::sin(angle)) + m.target;
      const Eigen::Vector2d x = xi - m.target;  // the evaluator's centred state, bit for bit
      const auto e = bmds::evaluate(view, State(xi));
      if (e.domain_weight != 0.0) continue;
      ++outside;
      for (int i = 0; i < 2; ++i) {
        double expected = 0;
        for (int j = 0; j < 2; ++j) expected += view.A[i * 2 + j] * x[j];
        CHECK(e.velocity[i] == expected);
      }
      CHECK(e.region == 0);
    }
  }
  CHECK(outside > 20);
}

TEST_CASE("the blend's weights sum to one: with every A^k = 0 and B^k = c, f = beta c") {
  ModelFile m = fixture();
  const Eigen::Vector2d c(0.3, -0.2);
  for (auto& g : m.gaussians) {
    g.A.setZero();
    g.B = c;
  }
  m.field = smooth(6.0, 1.0, 0.0);
  const auto view_model = bmds::model::pack_model(m);
  const Extent e = extent_of(m);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int in_domain = 0, in_band = 0;
  for (int n = 0; n < 20000; ++n) {
    Eigen::VectorXd x(2);
    for (int i = 0; i < 2; ++i) x[i] = e.lo[i] + unit(rng) * (e.hi[i] - e.lo[i]);
    const auto r = bmds::evaluate(view_model.view(), State(x));
    in_domain += r.in_domain;
    in_band += r.domain_weight > 0 && r.domain_weight < 1;
    for (int i = 0; i < 2; ++i) CHECK(std::abs(r.velocity[i] - r.domain_weight * c[i]) <= 1e-14);
  }
  CHECK(in_domain > 100);
  CHECK(in_band > 100);
}

TEST_CASE("a tree of two chains: each branch is driven by its own pairs, continuously") {
  // G^1 at the target; chain A = G^2, G^3 along +x; chain B = G^4, G^5 along +y.
  ModelFile m;
  m.dim = 2;
  m.target = Eigen::Vector2d(1.0, 2.0);
  m.alpha = 0.5;
  m.delta = 1e-3;
  const auto gaussian = [](Eigen::Vector2d mu, Eigen::Vector2d velocity) {
    bmds::model::GaussianRecord g;
    g.mu = Eigen::Vector4d(mu[0], mu[1], velocity[0], velocity[1]);
    g.sigma = Eigen::Matrix4d::Identity() * 0.04;
    g.A = -Eigen::Matrix2d::Identity();
    g.B = velocity + mu;  // B = mu_v - A mu_x
    g.v = velocity.norm() > 0 ? Eigen::Vector2d(velocity.normalized()) : Eigen::Vector2d(1, 0);
    return g;
  };
  m.gaussians = {gaussian({0, 0}, {0, 0}), gaussian({0.5, 0}, {-1, 0}), gaussian({1, 0}, {-1, 0}),
                 gaussian({0, 0.5}, {0, -1}), gaussian({0, 1}, {0, -1})};
  m.gaussians[0].B.setZero();
  m.parents = {-1, 0, 1, 0, 3};
  m.field = smooth(4.0, 1.0, 0.0);
  const auto packed = bmds::model::pack_model(m);
  const auto at = [&](double x, double y) {
    return bmds::evaluate(packed.view(), State(Eigen::Vector2d(x, y) + m.target));
  };
  const auto on_a = at(0.8, 0.0), on_b = at(0.0, 0.8);
  CHECK(on_a.branch == 3);  // the pair (G^2, G^3): 1-based upper Gaussian
  CHECK(on_b.branch == 5);  // the pair (G^4, G^5)
  CHECK(on_a.velocity[0] < 0);
  CHECK(std::abs(on_a.velocity[1]) < 1e-3 * std::abs(on_a.velocity[0]));
  CHECK(on_b.velocity[1] < 0);
  CHECK(std::abs(on_b.velocity[0]) < 1e-3 * std::abs(on_b.velocity[1]));
  // Across the diagonal between the two chains the field changes smoothly.
  double worst = 0.0;
  Eigen::Vector2d previous(at(0.9, 0.6).velocity[0], at(0.9, 0.6).velocity[1]);
  for (int s = 1; s <= 3000; ++s) {
    const double t = s / 3000.0;
    const auto e = at(0.9 - 0.3 * t, 0.6 + 0.3 * t);
    const Eigen::Vector2d f(e.velocity[0], e.velocity[1]);
    worst = std::max(worst, (f - previous).norm());
    previous = f;
  }
  CHECK(worst < 0.01);
  // The paper's rule on the same tree switches branch there with a jump.
  m.field = FieldSpec{};
  const auto hard = bmds::model::pack_model(m);
  double hard_worst = 0.0;
  Eigen::Vector2d hard_prev(0, 0);
  for (int s = 0; s <= 3000; ++s) {
    const double t = s / 3000.0;
    const auto e = bmds::evaluate(hard.view(),
                                  State(Eigen::Vector2d(0.9 - 0.3 * t, 0.6 + 0.3 * t) + m.target));
    const Eigen::Vector2d f(e.velocity[0], e.velocity[1]);
    if (s > 0) hard_worst = std::max(hard_worst, (f - hard_prev).norm());
    hard_prev = f;
  }
  CHECK(hard_worst > 0.3);
}

TEST_CASE("the plane blend is one-sided: on Phi^k and before it G^k drives only its pair before") {
  ModelFile m = fixture();
  const Extent e = extent_of(m);
  m.field = smooth(8.0, 1.0, 1.2 * e.peak);
  const auto packed = bmds::model::pack_model(m);
  const auto view = packed.view();
  const int d = m.dim;
  int planes = 0;
  for (int k = 1; k < view.num_gaussians; ++k) {
    const Eigen::Map<const Eigen::VectorXd> mu(view.mu_x + k * d, d), v(view.normal + k * d, d);
    const double width = 1.0 / view.plane_slope[k];  // plane_softness x the std along v^k
    const Eigen::VectorXd tangent = Eigen::Vector2d(-v[1], v[0]) * width;
    const auto past = [&](double along, double side) {
      const Eigen::VectorXd x = mu + along * width * v + side * tangent;
      return bmds::detail::past_plane(view, k, x.data());
    };
    for (double side : {-2.0, 0.0, 3.0}) {
      CHECK(past(0.0, side) < 1e-12);  // on the plane (up to rounding): only the pair before
      CHECK(past(-0.5, side) == 0.0);
      CHECK(past(1.0, side) == Approx(0.5).margin(1e-12));
      CHECK(past(2.0, side) == 1.0);
      CHECK(past(0.3, side) > 0.0);
    }
    ++planes;
  }
  CHECK(planes == 7);
}
