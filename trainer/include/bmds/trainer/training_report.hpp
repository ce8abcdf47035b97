// What a training run reports: the parameters as resolved, the counts of every check, the
// merges and their rejections per condition; written as the model file's "parameters" and
// "report" objects (docs/model-format.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "bmds/model/model_file.hpp"
#include "bmds/trainer/parameters.hpp"

namespace bmds::trainer {

struct ConditionCount {
  long checked = 0;   ///< points where the condition applies
  long failed = 0;    ///< points where it is violated beyond the tolerance
  long boundary = 0;  ///< points within the tolerance band (|value| <= 1e-9 x scale): not failures
};

/// Why a candidate merge was rejected: the first check it failed.
struct RejectionCounts {
  long accuracy = 0, a = 0, b = 0, c = 0, d2 = 0, e = 0;
  long convergence = 0;  ///< a start whose trajectory failed for an earlier model fails again
};

/// The merges of one restart.
struct MergeCounts {
  long attempts = 0;
  long accepted = 0;
  int backtracked = 0;  ///< accepted merges undone because the final convergence check failed
  RejectionCounts rejections;
};

struct RestartReport {
  int K = 0;
  double e_bar = 0.0;
  double e_bar_literal = 0.0;
  MergeCounts merges;
};

/// The sampled checks of one model on one point set.
struct CheckCounts {
  ConditionCount b, c, c_other_side, d2;
  long edge_points = 0;
};

/// The final model on fresh points that took no part in any decision.
struct ValidationReport {
  int points = 0;
  std::uint64_t seed = 0;
  bool a = false;
  bool e = false;
  long b_rim_points = 0;  ///< points of D's rim, where (b) is not required
  CheckCounts counts;
  ConditionCount initial_b;  ///< (b) of the initial model on the same points
  long b_new = 0;            ///< points where the final model violates (b), the initial not
  int round = 0;             ///< earlier validations whose new (b) failures joined the checks
};

/// Whether the final model's sampled certificate holds (docs/model-format.md).
struct CertificateReport {
  bool holds = false;
  long b_failed = 0;   ///< validation points where the final model violates (b)
  long b_allowed = 0;  ///< those where the initial model does
  long b_new = 0;      ///< points where the final model violates (b) and the initial does not
  std::string reason;  ///< why it does not hold (empty when it holds)
};

struct ConvergenceReport {
  int starts = 0;
  int converged = 0;
  double slowest_s = 0.0;
  double dt_s = 0.0;
  double radius = 0.0;
  long domain_switches = 0;
};

/// The check set the merges were checked on, as it ended.
struct CheckSetReport {
  std::string kind;
  long points = 0;  ///< drawn from the initial model
  long added = 0;   ///< added where the acceptance set or a validation found (b) violations
  std::uint64_t seed = 0;
  long plane_points_added = 0;  ///< smooth field: where the acceptance set found (c) violations
};

/// A Gaussian of the initial model whose Sxx regularization the repair raised.
struct RepairedGaussian {
  int first_sample = 0;  ///< its aligned sample range (1 = target end)
  int last_sample = 0;
  double rho_x_scale = 1.0;  ///< the factor on rho_x (or rho_x_few)
};

/// The repair of the initial model (EXTENSION, docs/interpretation.md).
struct RepairReport {
  int rounds = 0;       ///< 0: the initial model passed as built
  std::string failure;  ///< what the initial model as built failed (empty: nothing)
  ConditionCount b, c;  ///< its (b) and (c) counts on its check set
  int d1_failed = 0;    ///< its (d1) trajectories that did not converge
  std::vector<RepairedGaussian> gaussians;
};

/// One candidate width of the smooth field's band (EXTENSION, docs/interpretation.md).
struct BandCandidate {
  double width = 0.0;
  double lodo_error = 0.0;  ///< leave-one-demo-out velocity error (band_selection.hpp)
  bool checked = false;     ///< the certificate was tried on this width
  bool certified = false;
  ConditionCount g;  ///< (g): band points without progress whose trajectory fails
  int converged = 0, starts = 0;
};

/// The band width chosen for the smooth field.
struct BandReport {
  double width = 0.0;
  double merged_with = 0.0;               ///< the width the merges were checked at
  std::vector<BandCandidate> candidates;  ///< in the order of the parameters' band_widths
};

struct TrainingReport {
  // The "parameters" object.
  TrainParameters parameters;  ///< as used: b_core and context_keys resolved
  double e_max = 0.0;
  CheckSetReport check_set;
  // The "report" object.
  int K = 0;
  int K_initial = 0;
  double e_bar = 0.0;
  double e_bar_literal = 0.0;
  double e_bar_initial = 0.0;
  double e_bar_literal_initial = 0.0;
  RepairReport repair;
  MergeCounts merges;  ///< of the restart that won
  std::vector<RestartReport> restarts;
  double a1_spectral_radius_initial = 0.0;
  double a1_spectral_radius = 0.0;
  double a1_max_sym_eigenvalue = 0.0;
  CheckCounts initial_checks;
  ValidationReport validation;
  CertificateReport certificate;
  ConvergenceReport convergence;
  BandReport band;                      ///< smooth field only
  std::vector<int> dropped_leading;     ///< per demo
  std::vector<int> dropped_stationary;  ///< per demo
  Eigen::VectorXd box_min, box_max;     ///< the demos' box, original coordinates
  int demos = 0;
  /// The pattern groups found (demos 1-based), one chain of the model each.
  std::vector<std::vector<int>> patterns;
  std::vector<std::string> warnings;
};

/// Sets the "parameters" and "report" objects of a trained model file from `report`.
void record_training(const TrainingReport& report, model::ModelFile& file);

}  // namespace bmds::trainer
