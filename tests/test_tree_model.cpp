// A model of two patterns (a tree: two chains from G^1, trained by `bmds train` on the example
// with two demos mirrored through the target; tests/data/example_tree.json): the generated
// double header evaluates the trainer's view bit for bit, the float header stays within
// rounding of it, and a roll-out from each chain's start runs along its own chain to the
// target, never through the other pattern's Gaussians. Control: the same Gaussians read as one
// chain send a start through them.
#include <algorithm>
#include <catch2/catch.hpp>
#include <set>
#include <string>

#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/runtime/evaluate.hpp"
#include "example_tree_double.hpp"
#include "example_tree_float.hpp"
#include "support/state_samples.hpp"

namespace {

using bmds::model::ModelFile;

ModelFile tree_model() {
  return bmds::model::read_model_file(std::string(BMDS_TEST_DATA_DIR) + "/example_tree.json");
}

// The Gaussians (0-based) whose subregions an Euler roll-out from `start` passes through, and
// whether it reached the target.
template <typename View>
bool roll_out(const View& view, const ModelFile& m, Eigen::Vector2d x, std::set<int>& visited) {
  const double dt = 0.002, radius = 0.5;
  for (int step = 0; step < 100000; ++step) {
    if ((x - m.target).norm() < radius) return true;
    const auto ev = bmds::evaluate(view, bmds::StateVector<double, View::Dim>(x));
    if (ev.status != bmds::Status::kOk) return false;
    if (ev.region > 0) visited.insert(ev.region - 1);
    if (ev.branch > 0) visited.insert(ev.branch - 1);
    x += dt * Eigen::Vector2d(ev.velocity[0], ev.velocity[1]);
  }
  return false;
}

// The Gaussians of the chain that ends at start Gaussian `k`, G^1 left out.
std::set<int> chain_of(const ModelFile& m, int k) {
  std::set<int> out;
  for (; k > 0; k = m.parents[static_cast<size_t>(k)]) out.insert(k);
  return out;
}

bool crosses(const std::set<int>& visited, const std::set<int>& other) {
  for (int k : other) {
    if (visited.count(k)) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("a two-pattern tree: the header's bits are the trainer view's, float within rounding") {
  const ModelFile m = tree_model();
  REQUIRE(m.parents == std::vector<int>{-1, 0, 1, 0, 3, 4});
  const auto packed = bmds::model::pack_model(m);
  int mismatches = 0, far_float = 0, states = 0;
  for (const Eigen::VectorXd& x : bmds::test::sample_states(m, 20000, 31, 1e30)) {
    const auto view = bmds::evaluate(packed.view(), bmds::model::PackedState(x));
    const auto header = exampletree::evaluate(exampletree::State(Eigen::Vector2d(x)));
    const auto single = exampletreef::evaluate(exampletreef::State(x.cast<float>()));
    ++states;
    mismatches += view.velocity[0] != header.velocity[0] || view.velocity[1] != header.velocity[1];
    const Eigen::Vector2d f(header.velocity[0], header.velocity[1]);
    const Eigen::Vector2d ff(single.velocity[0], single.velocity[1]);
    far_float += (f - ff).norm() > 1e-3 * m.field.speed_cap;
  }
  CHECK(mismatches == 0);
  WARN(far_float << " of " << states << " states: float header off by more than 1e-3 x the cap");
  CHECK(far_float * 1000 <= states);
}

TEST_CASE("a two-pattern tree: each chain's start rolls out along its own chain to the target") {
  const ModelFile m = tree_model();
  ModelFile as_chain = m;
  as_chain.parents.clear();
  const auto chain_packed = bmds::model::pack_model(as_chain);
  int crossed_as_chain = 0;
  for (const auto& [start, other_start] : {std::pair{2, 5}, std::pair{5, 2}}) {
    INFO("from the centre of G^" << start + 1);
    const std::set<int> own = chain_of(m, start);
    // Both chains leave G^1 at the target, where their first Gaussians meet: the rest of the
    // other chain is the other pattern.
    std::set<int> other = chain_of(m, other_start);
    other.erase(*other.begin());
    const Eigen::Vector2d x0 = m.target + m.gaussians[static_cast<size_t>(start)].mu.head(2);
    std::set<int> visited;
    CHECK(roll_out(exampletree::kModel, m, x0, visited));
    CHECK(std::includes(visited.begin(), visited.end(), own.begin(), own.end()));
    CHECK(!crosses(visited, other));
    std::set<int> visited_as_chain;
    roll_out(chain_packed.view(), m, x0, visited_as_chain);
    crossed_as_chain += crosses(visited_as_chain, other);
  }
  CHECK(crossed_as_chain > 0);  // the control
}
