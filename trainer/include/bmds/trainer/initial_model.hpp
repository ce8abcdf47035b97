// The initial model of Algorithm 1 (Eq. 13, one Gaussian per aligned index) and the gates it
// must pass before merging starts: the accuracy bound and Theorem 1's sampled checks, with the
// repair of a model that fails them (EXTENSION, docs/interpretation.md).
#pragma once

#include <string>
#include <vector>

#include "bmds/trainer/accuracy.hpp"
#include "bmds/trainer/mixture_builder.hpp"
#include "bmds/trainer/stability.hpp"
#include "bmds/trainer/train.hpp"
#include "bmds/trainer/training_report.hpp"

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

/// The initial model, checked: (a), (b), (c), (e) on a check set drawn from it, (d2) on the edge
/// of D, (d1) from points of D. When a check fails ((b): at more than 1% of the check points),
/// the Sxx regularization of the Gaussians involved is raised by repair_factor and the model
/// rebuilt, up to repair_rounds times (none with params.repair off). Returns the checker of the
/// check set the model passed; `repair` records what was done. Throws TrainingError naming the
/// condition, and what was tried, when the model still fails. Adds a warning for the (b)
/// exceptions it tolerates and for the repair.
StabilityChecker checked_initial_model(MixtureBuilder& builder, const PreprocessedDemos& demos,
                                       const AlignedDemos& aligned, const TrainParameters& params,
                                       InitialModel& initial, RepairReport& repair,
                                       std::vector<std::string>& warnings,
                                       const ProgressFn& progress);

}  // namespace bmds::trainer
