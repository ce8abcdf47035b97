// The final model on fresh points that took no part in any decision (docs/interpretation.md,
// "Merging"), and the certificate the model file carries: whether Theorem 1's sampled
// conditions hold there, with no more (b) exceptions than the initial model has on the same
// points.
#pragma once

#include <string>
#include <vector>

#include "bmds/trainer/convergence.hpp"
#include "bmds/trainer/mixture.hpp"
#include "bmds/trainer/parameters.hpp"
#include "bmds/trainer/training_data.hpp"
#include "bmds/trainer/training_report.hpp"

namespace bmds::trainer {

/// (a), (b), (c), (e) and (d2) of `final_model` on a fresh set (seed + 2000003, another one
/// for every `round`), and the initial model's (b) count there. Adds warnings for the failures;
/// `b_new_points` gets the points where the final model violates (b) and the initial does not.
ValidationReport validate(const Mixture& final_model, const Mixture& initial,
                          const PreprocessedDemos& demos, const AlignedDemos& aligned,
                          const TrainParameters& params, int round,
                          std::vector<std::string>& warnings, double& a1_max_sym_eigenvalue,
                          Eigen::MatrixXd& b_new_points);

/// Holds when the validation finds (a), (e), (c) everywhere, (b) at no more points than the
/// initial model, and every start of the convergence check reaches the target.
CertificateReport certify(const ValidationReport& validation, const ConvergenceResult& convergence);

}  // namespace bmds::trainer
