// One restart of Algorithm 1: random untried adjacent pairs are merged through the acceptance
// step until none is left; then the model must pass the final check (convergence from every
// start, Theorem 1 on the denser acceptance set), else the last merges are undone and merging
// goes on from the last acceptable state.
#pragma once

#include <Eigen/Core>
#include <map>
#include <set>
#include <vector>

#include "bmds/trainer/convergence.hpp"
#include "bmds/trainer/initial_model.hpp"
#include "bmds/trainer/merge_step.hpp"
#include "bmds/trainer/random.hpp"

namespace bmds::trainer {

/// The checks every restart shares.
struct TrainingChecks {
  StabilityChecker check;       ///< merges are checked here; grows with the acceptance set's finds
  MeshVerdicts initial_mesh;    ///< the initial model's (b) verdicts on `check`
  StabilityChecker acceptance;  ///< a restart's model must pass it
  long acceptance_budget = 0;   ///< the initial model's (b) failures on `acceptance`
  std::vector<Eigen::VectorXd> starts;         ///< of the convergence check (target-centred)
  std::vector<Eigen::VectorXd> failed_starts;  ///< of `starts`, failed once: merges check them

  /// Grows `check` by `points` and redoes the initial model's verdicts on it.
  void add_check_points(const Eigen::MatrixXd& points, const Mixture& initial);
};

struct RestartOutcome {
  Mixture model;
  Accuracy error;
  MergeCounts merges;
  ConvergenceResult convergence;  ///< of `model`
};

class Restart {
 public:
  Restart(MixtureBuilder& builder, TrainingChecks& checks, const InitialModel& initial,
          const PreprocessedDemos& demos, const TrainParameters& params,
          const ProgressFn& progress);

  /// Restart number `restart` (0-based; it seeds the merge order).
  RestartOutcome run(int restart);

 private:
  using Tried = std::set<std::vector<int>>;

  void merge_all(int restart, Random& rng, std::vector<MergeState>& history, Tried& tried,
                 MergeCounts& counts);
  bool acceptable(const Mixture& model, ConvergenceResult& convergence);
  bool passes_acceptance_set(const Mixture& model);
  ConvergenceResult converge(const Mixture& model);
  static std::vector<int> ranges(const Mixture& model);
  void backtrack(std::vector<MergeState>& history, Tried& tried, RestartOutcome& run);
  void add_final_failures(const Mixture& model, const ConvergenceResult& convergence);
  bool passes_merge_checks(const Mixture& model);
  MeshVerdicts full_mesh(const Mixture& model);
  std::vector<int> pair_key(const Mixture& model, int i) const;
  void say(const std::string& line) const;

  MixtureBuilder& builder_;
  TrainingChecks& checks_;
  const InitialModel& initial_;
  const PreprocessedDemos& demos_;
  const TrainParameters& params_;
  const ProgressFn& progress_;
  MergeStep step_;
  std::map<std::vector<int>, ConvergenceResult> converged_;  ///< by ranges(model)
  std::map<std::vector<int>, bool> accepted_;                ///< by ranges(model)
};

}  // namespace bmds::trainer
