// End to end on the bundled example: BM training ends with every condition satisfied, the
// trajectories converge (checked independently of the trainer), and the result is reproducible.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>

#include "bmds/model/packed_model.hpp"
#include "bmds/runtime/evaluate.hpp"
#include "bmds/trainer/example_demonstrations.hpp"
#include "bmds/trainer/random.hpp"
#include "bmds/trainer/train.hpp"
#include "support/trajectories.hpp"

using namespace bmds::model;
using namespace bmds::trainer;
namespace fs = std::filesystem;

namespace {

// The paper's field: the tests below read Eq. 10's regions and its fallback outside D.
TrainParameters paper_field() {
  TrainParameters p;
  p.smooth_field = false;
  return p;
}

const TrainingResult& trained_example() {
  static const TrainingResult result = train(make_example_demonstrations(1), paper_field());
  return result;
}

// The bounding box of the example's demonstrations.
std::pair<Eigen::Vector2d, Eigen::Vector2d> example_box() {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (const Demonstration& d : make_example_demonstrations(1)) {
    lo = lo.cwiseMin(d.pos.rowwise().minCoeff());
    hi = hi.cwiseMax(d.pos.rowwise().maxCoeff());
  }
  return {lo, hi};
}

}  // namespace

TEST_CASE("training on the bundled example satisfies every condition") {
  const TrainingResult& result = trained_example();
  const nlohmann::json& r = result.model.report;
  INFO(r.dump(1));
  CHECK(r["K"].get<int>() < r["K_initial"].get<int>());
  CHECK(r["K"].get<int>() <= 10);
  CHECK(r["e_bar"].get<double>() <= r["e_max"].get<double>());
  CHECK(r["validation"]["a"].get<bool>());
  CHECK(r["validation"]["e"].get<bool>());
  CHECK(r["validation"]["b"]["failed"].get<long>() == 0);
  CHECK(r["validation"]["c"]["failed"].get<long>() == 0);
  CHECK(r["validation"]["d2"]["failed"].get<long>() == 0);
  CHECK(r["validation"]["b"]["checked"].get<long>() > 1000);
  CHECK(r["convergence"]["converged"] == r["convergence"]["starts"]);
  for (const GaussianRecord& g : result.model.gaussians) {
    CHECK(Eigen::LLT<Eigen::MatrixXd>(g.sigma).info() == Eigen::Success);
  }
}

TEST_CASE("trajectories of the trained example converge from a 16x16 grid and the demo starts") {
  const TrainingResult& result = trained_example();
  const ModelFile& m = result.model;
  const Demonstrations demos = make_example_demonstrations(1);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  std::vector<Eigen::VectorXd> starts;
  for (const Demonstration& d : demos) {
    lo = lo.cwiseMin(d.pos.rowwise().minCoeff());
    hi = hi.cwiseMax(d.pos.rowwise().maxCoeff());
    starts.push_back(d.pos.col(0));
  }
  const Eigen::Vector2d centre = 0.5 * (lo + hi), half = 0.75 * (hi - lo);  // box x 1.5
  for (const Eigen::VectorXd& s : bmds::test::grid_starts(centre - half, centre + half, 16)) {
    starts.push_back(s);
  }
  const double diag = (hi - lo).norm();
  const auto roll = bmds::test::rollouts(m, starts, 0.01 * diag, 0.002, 60.0);
  INFO(
      roll.failed.size() << " starts fail, first "
                         << (roll.failed.empty() ? Eigen::VectorXd() : roll.failed[0]).transpose());
  CHECK(roll.converged == roll.starts);
  CHECK(roll.starts == 256 + static_cast<int>(demos.size()));
}

TEST_CASE("the trained example's field: f(target) = 0 exactly and (b) holds in D's core") {
  const ModelFile& m = trained_example().model;
  const PackedModel packed = pack_model(m);
  const PackedView view = packed.view();
  const auto at_target = bmds::evaluate(view, bmds::model::PackedState(m.target));
  CHECK(at_target.velocity.isZero(0.0));
  CHECK(at_target.status == bmds::Status::kOk);
  const std::uint64_t seed = 20261212;
  INFO("seed " << seed);
  Random rng(seed);
  const auto [lo, hi] = example_box();
  int checked = 0;
  for (int n = 0; n < 20000; ++n) {
    PackedState x(2);
    x << rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1]);
    const Eigen::VectorXd centred = x - m.target;
    const auto ev = bmds::evaluate(view, x);
    REQUIRE(ev.status == bmds::Status::kOk);
    REQUIRE(std::isfinite(ev.velocity.norm()));
    const int k = ev.region - 1;
    if (ev.region <= 1 || ev.region >= static_cast<int>(m.gaussians.size()))
      continue;  // (b) of the middle regions
    // (b) is required in D's core p >= min p over the training points = delta / alpha (b_core 1).
    double p = 0.0;
    for (const GaussianRecord& g : m.gaussians) {
      const Eigen::MatrixXd sxx = g.sigma.topLeftCorner(2, 2);
      const Eigen::VectorXd diff = centred - g.mu.head(2);
      p += std::exp(-0.5 * diff.dot(sxx.llt().solve(diff))) /
           (2.0 * M_PI * std::sqrt(sxx.determinant()));
    }
    p /= static_cast<double>(m.gaussians.size());
    if (p < m.delta / m.alpha) continue;
    const auto rate = [&](int j) {
      const Eigen::MatrixXd sxx = m.gaussians[static_cast<size_t>(j)].sigma.topLeftCorner(2, 2);
      const Eigen::VectorXd mu = m.gaussians[static_cast<size_t>(j)].mu.head(2);
      return (centred - mu).dot(sxx.llt().solve(Eigen::VectorXd(ev.velocity)));
    };
    CHECK(rate(k + 1) - rate(k) > -1e-9 * (std::abs(rate(k + 1)) + std::abs(rate(k))));
    ++checked;
  }
  CHECK(checked > 1000);
}

TEST_CASE("the trained example's pair weights sum to 1: equal linear systems are reproduced") {
  // The trained Gaussians (so the trained densities, regions and D) with one linear system A x
  // (x = xi - xi*) for every k, A^1 of the model: in Omega^k (k < K) Eq. 10 gives
  // (w_k + w_k+1) A x, so any departure of the pair weights' sum from 1 shows in f. The error
  // budget: the weights (1 + e, 1/(1 + e), e/(1 + e): 3 roundings), the two products and their
  // sum, 6 u |A x| to first order (u = 2^-53; the two terms are the same bits), plus
  // 2 gamma_2 sum_j |a_ij x_j| in case the evaluator sums A x in another order than this test.
  // Omega^K and the fallback outside D are A x itself and must meet the same bound.
  ModelFile m = trained_example().model;
  const Eigen::MatrixXd a = m.gaussians[0].A;
  for (GaussianRecord& g : m.gaussians) {
    g.A = a;
    g.B.setZero();
  }
  const PackedModel packed = pack_model(m.target, m.gaussians, m.delta);
  const PackedView view = packed.view();
  const std::uint64_t seed = 20261213;
  INFO("seed " << seed);
  Random rng(seed);
  const auto [lo, hi] = example_box();
  const double u = std::numeric_limits<double>::epsilon() / 2;
  int blended = 0;
  for (int n = 0; n < 20000; ++n) {
    PackedState xi(2);
    xi << rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1]);
    const auto ev = bmds::evaluate(view, xi);
    REQUIRE(ev.status == bmds::Status::kOk);
    if (ev.in_domain && ev.region < static_cast<int>(m.gaussians.size())) ++blended;
    for (int i = 0; i < 2; ++i) {
      double want = 0.0, magnitude = 0.0;
      for (int j = 0; j < 2; ++j) {
        want += a(i, j) * (xi[j] - m.target[j]);
        magnitude += std::abs(a(i, j) * (xi[j] - m.target[j]));
      }
      INFO("xi = " << xi.transpose() << ", region " << ev.region);
      CHECK(std::abs(ev.velocity[i] - want) <= 6 * u * std::abs(want) + 4.001 * u * magnitude);
    }
  }
  CHECK(blended > 5000);
}

TEST_CASE("training is reproducible: same seed and input give a byte-identical model file") {
  TrainParameters p;
  p.restarts = 1;
  const fs::path dir = fs::temp_directory_path() / ("bmds_repro_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto model_bytes = [&](const TrainParameters& params, const std::string& name) {
    const std::string path = (dir / name).string();
    write_model_file(path, train(make_example_demonstrations(3), params).model);
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string a = model_bytes(p, "a.json");
  const std::string b = model_bytes(p, "b.json");
  p.seed = 2;
  const std::string c = model_bytes(p, "c.json");
  fs::remove_all(dir);
  REQUIRE(a.size() > 1000);
  CHECK(a == b);
  CHECK(a != c);  // control: the comparison sees another seed's file
}

TEST_CASE("a user e_max below the initial error stops training with the initial value") {
  TrainParameters p;
  p.e_max = 0.01;
  CHECK_THROWS_WITH(train(make_example_demonstrations(1), p),
                    Catch::Contains("initial model's error") && Catch::Contains("e_max = 0.01"));
}

namespace {

// Demos 3 and 4 mirrored through the target: they reach it from the other side, the other way.
Demonstrations two_patterns() {
  Demonstrations demos = make_example_demonstrations(1, 4);
  for (size_t i = 2; i < 4; ++i) {
    demos[i].pos *= -1.0;
    if (demos[i].vel.size() > 0) demos[i].vel *= -1.0;
  }
  return demos;
}

TrainParameters quick() {
  TrainParameters p;
  p.restarts = 1;
  p.num_samples = 30;
  return p;
}

}  // namespace

TEST_CASE("demonstrations of two patterns train one model: a chain per group, both from G^1") {
  const Demonstrations demos = two_patterns();
  const TrainingResult tree = train(demos, quick());
  INFO(tree.model.report.dump(1));
  CHECK(tree.report.patterns == std::vector<std::vector<int>>{{1, 2}, {3, 4}});
  const std::vector<int>& parents = tree.model.parents;
  REQUIRE(parents.size() == tree.model.gaussians.size());
  CHECK(std::count(parents.begin(), parents.end(), 0) == 2);  // two chains leave G^1
  CHECK(tree.report.certificate.holds);
  CHECK(tree.report.convergence.converged == tree.report.convergence.starts);
  // Integrated here, not by the trainer: every demo's start reaches the target.
  std::vector<Eigen::VectorXd> starts;
  for (const Demonstration& d : demos) starts.push_back(d.pos.col(0));
  const auto roll = bmds::test::rollouts(tree.model, starts, 0.5, 0.005, 120.0);
  CHECK(roll.converged == roll.starts);
  // The control: the same demos on one chain (the paper's reading) fit them worse.
  TrainParameters one = quick();
  one.pattern_similarity = -1.0;
  const TrainingResult chain = train(demos, one);
  CHECK(chain.model.parents.empty());
  CHECK(chain.report.patterns.size() == 1);
  CHECK(tree.report.e_bar < 0.8 * chain.report.e_bar);
}

TEST_CASE("(b) skips only D's rim, and --b-core = alpha requires it everywhere in D") {
  TrainParameters p = paper_field();
  p.restarts = 1;
  const nlohmann::json with_rim =
      train(make_example_demonstrations(1), p).model.report["validation"];
  CHECK(with_rim["b_rim_points"].get<long>() > 0);
  CHECK(with_rim["b_rim_points"].get<long>() <
        with_rim["b"]["checked"].get<long>());  // a rim, not D
  p.b_core = p.alpha;
  const nlohmann::json everywhere =
      train(make_example_demonstrations(1), p).model.report["validation"];
  CHECK(everywhere["b_rim_points"].get<long>() == 0);
  CHECK(everywhere["b"]["failed"].get<long>() == 0);
  p.b_core = 0.5 * p.alpha;
  CHECK_THROWS_WITH(train(make_example_demonstrations(1), p), Catch::Contains("--b-core"));
}

TEST_CASE(
    "the bundled example trains with the default (smooth) field, its initial model as built") {
  // Under the smooth field with a symmetric plane blend, half of G^2's share drives Omega^1's
  // pair on Phi^2, whose large B^1 (it cancels the whole blend at the target) points back
  // across the plane: (c) failed at 6 plane points and the initial model was refused.
  TrainParameters p;
  p.repair = false;  // the initial model as built must pass
  const TrainingResult result = train(make_example_demonstrations(1), p);
  const nlohmann::json& r = result.model.report;
  INFO(r.dump(1));
  CHECK(result.model.field.smooth);                // the default
  CHECK(result.model.field.lyapunov.size() == 0);  // off by default in 2-D
  CHECK(r["K"].get<int>() < r["K_initial"].get<int>());
  CHECK(r["validation"]["a"].get<bool>());
  CHECK(r["validation"]["b"]["failed"].get<long>() == 0);
  CHECK(r["validation"]["c"]["failed"].get<long>() == 0);
  CHECK(r["validation"]["c"]["checked"].get<long>() > 100);
  CHECK(r["convergence"]["converged"] == r["convergence"]["starts"]);
}
