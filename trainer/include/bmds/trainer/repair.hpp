// EXTENSION (docs/interpretation.md, "Repairing the initial model"): where the initial model
// fails a condition of Theorem 1, the Gaussians involved are found, so that their
// regularization can be raised (Binary Merging only removes Gaussians: it cannot recover from a
// bad start).
#pragma once

#include <vector>

#include "bmds/trainer/convergence.hpp"
#include "bmds/trainer/stability.hpp"

namespace bmds::trainer {

/// The Gaussians (0-based, ascending, without repeats) whose dynamics govern the failures of
/// `result`: the pair of each subregion where (b) fails (only when (b) fails at more than
/// `b_budget` points), G^k and G^(k+1) for each plane Phi^k where (c) fails, G^1 and G^2 when
/// (a) or (e) fails, and the Gaussian nearest to where each trajectory of (d1) that did not
/// converge ended, with its neighbours. `mesh` holds the (b) verdicts of `checker`'s points.
std::vector<int> offending_gaussians(const Mixture& model, const StabilityChecker& checker,
                                     const MeshVerdicts& mesh, const StabilityResult& result,
                                     long b_budget, const ConvergenceResult& d1);

}  // namespace bmds::trainer
