// The acceptance step of Algorithm 1: one candidate merge of an adjacent pair, accepted when it
// keeps the accuracy bound and Theorem 1's sampled checks. The checks cover what the merge
// changes: (b) at the check points it can affect (the rest keep their verdicts), (c) on the
// planes of the merged Gaussian and its neighbours, (d2) on the whole edge of D.
#pragma once

#include <vector>

#include "bmds/trainer/accuracy.hpp"
#include "bmds/trainer/mixture_builder.hpp"
#include "bmds/trainer/stability.hpp"
#include "bmds/trainer/training_report.hpp"

namespace bmds::trainer {

/// One state of a restart's merge sequence, with the verdicts its checks left for the next.
struct MergeState {
  Mixture model;
  MeshVerdicts mesh;     ///< (b) on the check set, per point
  EdgeVerdicts edge;     ///< the edge of D, projected for this model, and (d2) there
  std::vector<int> key;  ///< the pair whose merge produced it (empty for the initial model)
};

/// The outcome of a candidate merge: accepted, or the first check it failed.
enum class Verdict { kAccepted, kAccuracy, kA, kB, kC, kD2, kE, kConvergence };

void count_rejection(Verdict verdict, RejectionCounts& counts);

class MergeStep {
 public:
  /// `allowed_d2`: the edge points where the initial model fails (d2); no merge may exceed it.
  /// `failed_starts`: starts of the convergence check whose trajectory failed for an earlier
  /// model; every merge must converge from them (the set may grow between merges).
  MergeStep(MixtureBuilder& builder, StabilityChecker& checker, const PreprocessedDemos& demos,
            const TrainParameters& params, double e_max, long allowed_d2,
            const std::vector<Eigen::VectorXd>& failed_starts);

  /// Merges Gaussians i and i+1 of `now`. `next` receives the candidate and its verdicts
  /// (complete only when accepted), `error` its e_bar.
  Verdict try_merge(const MergeState& now, int i, MergeState& next, Accuracy& error);

 private:
  Verdict check(const MergeState& now, int i, MergeState& next);
  Verdict check_whole_field(const Mixture& model, EdgeVerdicts& edge) const;

  MixtureBuilder& builder_;
  StabilityChecker& checker_;
  const PreprocessedDemos& demos_;
  const TrainParameters& params_;
  double e_max_;
  long allowed_d2_;
  const std::vector<Eigen::VectorXd>& failed_starts_;
};

}  // namespace bmds::trainer
