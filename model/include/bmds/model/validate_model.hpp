// Checks a model file's contents, so that no header is generated for a model that is malformed
// or visibly unstable (bmds codegen runs it before it writes anything). Throws InputError naming
// the file and the field.
#pragma once

#include <string>

#include "bmds/model/model_file.hpp"

namespace bmds::model {

struct ValidationOptions {
  int samples_per_gaussian = 200;  ///< sampled checks of Theorem 1 (b) and (c); 0 skips them
  unsigned seed = 20101;           ///< fixed: the same model always gets the same verdict
  /// Refuse a model whose certificate does not hold (ValidationReport::certificate_problem).
  /// `bmds codegen --allow-uncertified` and `bmds verify` (which reports it) turn it off.
  bool require_certificate = true;
  /// Refuse on any sampled (b)/(c) violation, also at most 1% of the points (by default
  /// reported in ValidationReport::sampled_summary, as the trainer tolerates them).
  bool strict = false;
};

/// Counts of the sampled checks (for the command's summary).
struct ValidationReport {
  int condition_b_points = 0;     ///< sampled points in D on which (b) was evaluated
  int condition_c_points = 0;     ///< plane points on which (c) was evaluated
  int boundary_band_skipped = 0;  ///< points too close to a region boundary to judge
  /// Points of D's rim, where the certificate does not state (b) (report.certificate's
  /// b_core_ratio, bound by its digest): not judged.
  int rim_skipped = 0;
  int condition_b_failures = 0;  ///< sampled points where (b) fails
  int condition_c_failures = 0;  ///< plane points where (c) fails
  std::string sampled_summary;   ///< the first failure and the counts; empty when none failed
  /// Why the model's stability certificate does not hold, empty when it does: the training
  /// report says it does not or was issued for other numbers, (a) or (e) fails, or more than 1%
  /// of the sampled points fail (b) or (c) (the trainer's tolerance for (b)).
  std::string certificate_problem;
  std::string certificate_field;  ///< the field certificate_problem is about
};

/// A malformed model is always refused: structure (dimensions, finiteness; read_model_file did
/// the shapes), Sigma^k symmetric and SPD, Sxx^k SPD, v^k unit, A^k = Svx^k (Sxx^k)^-1 and
/// B^k = mu_v^k - A^k mu_x^k for k > 1, mu_x^1 = 0, delta > 0, alpha in (0, 1]. The
/// certificate holds when Theorem 1 (a) f(0) = 0 with 0 in Omega^1 and D, (e) the symmetric
/// part of A^1 negative definite, hold and at most 1% of the sampled points fail (b) or (c) as
/// the trainer states them (docs/codegen.md, counted in the report); otherwise the model is
/// refused unless !options.require_certificate (then report.certificate_problem says why).
/// The training report's own certificate (report.certificate) must hold and carry this
/// model's field_digest (field_digest.hpp): an edited model has lost its certificate.
/// `file` is used in messages only.
ValidationReport validate_model(const ModelFile& model, const std::string& file,
                                const ValidationOptions& options = {});

}  // namespace bmds::model
