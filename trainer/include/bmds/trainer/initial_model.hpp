// The initial model of Algorithm 1 (Eq. 13, one Gaussian per aligned index) and the gates it
// must pass before merging starts: the accuracy bound and Theorem 1's sampled checks.
#pragma once

#include <string>
#include <vector>

#include "bmds/trainer/accuracy.hpp"
#include "bmds/trainer/mixture_builder.hpp"
#include "bmds/trainer/stability.hpp"
#include "bmds/trainer/train.hpp"

namespace bmds::trainer {

struct InitialModel {
  Mixture model;
  Accuracy error;
  double e_max = 0.0;      ///< the gate of every merge
  double a1_radius = 0.0;  ///< max|eig(A^1)| of its G^1
  StabilityResult checks;  ///< on the check set, with (d2) on the edge of D
  MeshVerdicts mesh;       ///< its (b) verdicts on the check set
  EdgeVerdicts edge;       ///< the edge of D, projected for it
};

/// Builds the initial model and sets e_max (given, or max(0.2, 1.15 x its error)). Throws
/// TrainingError when its error already exceeds a given e_max.
InitialModel build_initial_model(MixtureBuilder& builder, const TrainParameters& params,
                                 const ProgressFn& progress);

/// Checks (a), (b), (c), (e) on `checker`'s set, (d2) on the edge of D and (d1) from points of
/// D. Throws TrainingError naming the condition when one fails ((b): at more than 1% of the
/// check points); adds a warning for the (b) exceptions it tolerates.
void check_initial_model(InitialModel& initial, StabilityChecker& checker,
                         const PreprocessedDemos& demos, const TrainParameters& params,
                         std::vector<std::string>& warnings, const ProgressFn& progress);

}  // namespace bmds::trainer
