// Trajectories of the learned DS (Eq. 10 through the runtime evaluator), integrated with
// explicit Euler: condition (d1) and the final convergence check.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "bmds/trainer/mixture.hpp"
#include "bmds/trainer/parameters.hpp"
#include "bmds/trainer/training_data.hpp"

namespace bmds::trainer {

struct ConvergenceResult {
  int starts = 0;
  int converged = 0;
  double slowest_s = 0.0;    ///< longest time to reach the ball among converged starts
  long domain_switches = 0;  ///< in/out of D switches along all trajectories (chattering)
  double dt_s = 0.0;         ///< the Euler step it ran at
  std::vector<Eigen::VectorXd> failed;       ///< starts that did not converge (target-centred)
  std::vector<Eigen::VectorXd> failed_ends;  ///< where their trajectories were at the end
  bool all() const { return converged == starts; }
};

struct IntegrationSettings {
  double dt_s = 0.0;        ///< Euler step
  double max_time_s = 0.0;  ///< give up after this
  double radius = 0.0;      ///< success: |xi - target| < radius
  int threads = 0;          ///< threads that integrate the starts; 0: one per core
};

/// A step size that keeps Euler stable on the fallback A^1 xi (every eigenvalue lambda needs
/// dt < 2 |Re lambda| / |lambda|^2; half of that is taken), capped at `cap_s`.
double stable_step(const Mixture& model, double cap_s);

/// The settings of the checks: stable_step capped at the demos' sample period (a coarser step
/// misses trajectories that do not converge: measured on BendedLine), at most convergence_time x
/// the longest demo's duration, success within converge_radius x L of the target.
IntegrationSettings integration_settings(const Mixture& model, const PreprocessedDemos& demos,
                                         const TrainParameters& params);

/// Starts of the final convergence check (target-centred): every demo's first point, then in
/// d <= 2 a grid over the demo box x 1.5, in d > 2 random starts in it. For the smooth field
/// also a grid (d > 2: random starts) over the box x 3 and random starts in the box x 10.
std::vector<Eigen::VectorXd> convergence_starts(const PreprocessedDemos& demos,
                                                const TrainParameters& params, std::uint64_t seed);

/// Starts of (d1): up to `count` of `points` (d x P, target-centred) that lie in D, evenly
/// spread over them.
std::vector<Eigen::VectorXd> domain_starts(const Mixture& model, const Eigen::MatrixXd& points,
                                           int count);

/// Integrates from every start (target-centred), on settings.threads threads (the result does
/// not depend on their number). Stops a trajectory when it reaches the ball; with stop_at_failure,
/// stops at the first start that does not (then starts counts them all).
ConvergenceResult simulate(const Mixture& model, const std::vector<Eigen::VectorXd>& starts,
                           const IntegrationSettings& settings, bool stop_at_failure = false);

}  // namespace bmds::trainer
