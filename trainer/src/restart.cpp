#include "bmds/trainer/restart.hpp"

#include <algorithm>
#include <sstream>

#include "bmds/trainer/random.hpp"

namespace bmds::trainer {
namespace {

constexpr int kMaxBacktracks = 10;  // rounds of final check and backtracking per restart

std::string describe(const Mixture& m, const Accuracy& e) {
  std::ostringstream os;
  os << "K = " << m.size() << ", e_bar = " << e.mean_sqrt << " (literal " << e.literal << ")";
  return os.str();
}

}  // namespace

Restart::Restart(MixtureBuilder& builder, TrainingChecks& checks, const InitialModel& initial,
                 const PreprocessedDemos& demos, const TrainParameters& params,
                 const ProgressFn& progress)
    : builder_(builder),
      checks_(checks),
      initial_(initial),
      demos_(demos),
      params_(params),
      progress_(progress),
      step_(builder, checks.check, demos, params, initial.e_max, initial.checks.d2.failed,
            checks.failed_starts) {}

RestartOutcome Restart::run(int restart) {
  Random rng(Random::mix(params_.seed) + static_cast<std::uint64_t>(restart));
  RestartOutcome run;
  std::vector<MergeState> history{
      MergeState{initial_.model, checks_.initial_mesh, initial_.edge, {}}};
  Tried tried;
  for (int round = 0;; ++round) {
    merge_all(restart, rng, history, tried, run.merges);
    if (acceptable(history.back().model, run.convergence)) break;
    if (history.size() == 1) break;  // the initial model itself fails: nothing to undo
    backtrack(history, tried, run);
    if (round + 1 == kMaxBacktracks) break;
  }
  run.model = history.back().model;
  run.error = builder_.error(run.model);
  say("restart " + std::to_string(restart + 1) + " done: " + describe(run.model, run.error) + ", " +
      std::to_string(run.merges.attempts) + " attempts, " + std::to_string(run.merges.accepted) +
      " accepted, " + std::to_string(run.convergence.converged) + "/" +
      std::to_string(run.convergence.starts) + " starts converge");
  return run;
}

// Algorithm 1: random untried adjacent pairs (neighbours on a chain) until none is left.
void Restart::merge_all(int restart, Random& rng, std::vector<MergeState>& history, Tried& tried,
                        MergeCounts& counts) {
  for (;;) {
    const MergeState& now = history.back();
    std::vector<int> untried;
    for (int i = 0; i + 1 < now.model.size(); ++i) {
      if (builder_.mergeable(now.model, i) && tried.count(pair_key(now.model, i)) == 0)
        untried.push_back(i);
    }
    if (untried.empty()) return;
    const int i = untried[rng.index(untried.size())];
    ++counts.attempts;
    MergeState next;
    Accuracy error;
    const Verdict verdict = step_.try_merge(now, i, next, error);
    next.key = pair_key(now.model, i);
    if (verdict != Verdict::kAccepted) {
      count_rejection(verdict, counts.rejections);
      tried.insert(next.key);
      continue;
    }
    ++counts.accepted;
    history.push_back(std::move(next));
    if (counts.accepted % 10 == 0) {
      say("restart " + std::to_string(restart + 1) + ": " + std::to_string(counts.accepted) +
          " merges, " + describe(history.back().model, error));
    }
  }
}

// The sampled checks are not a proof: a restart's model must also pass (a), (b), (c), (e) on the
// acceptance set and converge from every start. The acceptance set goes first: it is the cheaper
// of the two, and `convergence` stays empty (all() holds) when it fails.
bool Restart::acceptable(const Mixture& model, ConvergenceResult& convergence) {
  convergence = ConvergenceResult{};
  if (!passes_acceptance_set(model)) return false;
  convergence = converge(model);
  return convergence.all();
}

// Both final checks are functions of the model alone (the starts and the acceptance set never
// change), and a model is identified by its Gaussians' sample ranges: the verdicts are kept, so
// that the states the binary search of backtrack() visits again are not simulated again. Only
// whether every start converges matters: the check stops at the first that does not.
ConvergenceResult Restart::converge(const Mixture& model) {
  const std::vector<int> key = ranges(model);
  auto it = converged_.find(key);
  if (it == converged_.end()) {
    it = converged_
             .emplace(key, simulate(model, checks_.starts,
                                    integration_settings(model, demos_, params_), true))
             .first;
  }
  return it->second;
}

bool Restart::passes_acceptance_set(const Mixture& model) {
  const std::vector<int> key = ranges(model);
  auto it = accepted_.find(key);
  if (it == accepted_.end()) {
    const long budget = checks_.acceptance_budget;
    const bool passed = checks_.acceptance.check_core(model, {}, true, budget).core_passed(budget);
    it = accepted_.emplace(key, passed).first;
  }
  return it->second;
}

std::vector<int> Restart::ranges(const Mixture& model) {
  std::vector<int> key;
  for (const model::GaussianRecord& g : model.gaussians) {
    key.push_back(g.first_sample);
    key.push_back(g.last_sample);
  }
  return key;
}

// Undoes the merges after the last acceptable state and forbids the one that broke it. What the
// final check found joins the merge checks, so that later merges are checked there too (else the
// same kind of merge fails again at the end); a binary search of these cheap checks then finds
// the last state that passes them (later states build on earlier ones), and the final check
// confirms it, or adds what it finds there and the search goes on below it.
void Restart::backtrack(std::vector<MergeState>& history, Tried& tried, RestartOutcome& run) {
  size_t good = history.size() - 1;
  do {
    add_final_failures(history[good].model, run.convergence);
    size_t bad = good;
    good = 0;
    while (bad - good > 1) {
      const size_t mid = (good + bad) / 2;
      (passes_merge_checks(history[mid].model) ? good : bad) = mid;
    }
  } while (!acceptable(history[good].model, run.convergence) && good > 0);
  tried.insert(history[good + 1].key);
  run.merges.backtracked += static_cast<int>(history.size() - 1 - good);
  history.resize(good + 1);
  history.back().mesh = full_mesh(history.back().model);
}

// A failed start joins the starts every merge converges from; the acceptance set's (b)
// violations join the check set, and for the smooth field its (c) violations the plane points.
void Restart::add_final_failures(const Mixture& model, const ConvergenceResult& convergence) {
  if (!convergence.all()) {
    checks_.failed_starts.push_back(convergence.failed.front());
  } else {
    const Eigen::MatrixXd missed = checks_.acceptance.failing_points(model);
    if (missed.cols() > 0) checks_.add_check_points(missed, initial_.model);
  }
  if (initial_.model.packed.field.smooth)
    checks_.check.add_plane_points(checks_.acceptance.failing_plane_points(model));
}

// The merge checks as they stand, on a whole model: (a), (b), (c), (e) on the check set with the
// initial model's (b) budget, and the failed starts. Cheap next to the final check.
bool Restart::passes_merge_checks(const Mixture& model) {
  const long budget = checks_.initial_mesh.failed_count;
  return checks_.check.check_core(model, {}, true, budget).core_passed(budget) &&
         simulate(model, checks_.failed_starts, integration_settings(model, demos_, params_), true)
             .all();
}

void TrainingChecks::add_check_points(const Eigen::MatrixXd& points, const Mixture& initial) {
  check.add_points(points);
  check.check_core(initial, {}, false, 0, nullptr, nullptr, &initial_mesh);
}

// Verdicts of every check point for `model`, after the check set has grown.
MeshVerdicts Restart::full_mesh(const Mixture& model) {
  MeshVerdicts mesh;
  checks_.check.check_core(model, {}, false, 0, nullptr, nullptr, &mesh);
  return mesh;
}

// A tried pair is identified by its two sample ranges and, with context_keys, by its
// neighbours' too: the checks of a merge depend on the pairs it forms with them.
std::vector<int> Restart::pair_key(const Mixture& model, int i) const {
  std::vector<int> key;
  const int lo = *params_.context_keys ? std::max(0, i - 1) : i;
  const int hi = *params_.context_keys ? std::min(model.size() - 1, i + 2) : i + 1;
  for (int j = lo; j <= hi; ++j) {
    key.push_back(model.gaussians[static_cast<size_t>(j)].first_sample);
    key.push_back(model.gaussians[static_cast<size_t>(j)].last_sample);
  }
  return key;
}

void Restart::say(const std::string& line) const {
  if (progress_) progress_(line);
}

}  // namespace bmds::trainer
