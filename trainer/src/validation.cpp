#include "bmds/trainer/validation.hpp"

#include "bmds/trainer/check_set.hpp"
#include "bmds/trainer/convergence.hpp"
#include "bmds/trainer/stability.hpp"

namespace bmds::trainer {

namespace {

void warn(const StabilityResult& r, const ValidationReport& v, std::vector<std::string>& warnings) {
  if (r.b.failed > 0) {
    warnings.push_back(std::to_string(r.b.failed) + " of " + std::to_string(r.b.checked) +
                       " validation points violate (b) in the final model (worst relative value " +
                       std::to_string(r.b_worst) + "; the initial model violates (b) at " +
                       std::to_string(v.initial_b.failed) +
                       " of these points, the final model at " + std::to_string(v.b_new) +
                       " where the initial model holds; first " + r.first_failure + ")");
  }
  if (r.d2.failed > 0) {
    warnings.push_back(std::to_string(r.d2.failed) + " of " + std::to_string(r.edge_points) +
                       " edge points of D fail (d2) in the final model (the fallback A^1 xi "
                       "opposes a demonstration that moves away from the target there)");
  }
}

}  // namespace

ValidationReport validate(const Mixture& final_model, const Mixture& initial,
                          const PreprocessedDemos& demos, const AlignedDemos& aligned,
                          const TrainParameters& params, int round,
                          std::vector<std::string>& warnings, double& a1_max_sym_eigenvalue,
                          Eigen::MatrixXd& b_new_points) {
  ValidationReport out;
  out.points = params.validation_points;
  out.seed = params.seed + 2000003 + 1000003 * static_cast<std::uint64_t>(round);
  out.round = round;
  StabilityChecker validator(
      make_check_set(initial, demos, aligned, params, out.seed, params.validation_points, true),
      params, demos.diag, demos.v_max);
  MeshVerdicts final_verdicts, initial_verdicts;
  StabilityResult r =
      validator.check_core(final_model, {}, false, 0, nullptr, nullptr, &final_verdicts);
  EdgeVerdicts edge = validator.edge_seeds(final_model, params.edge_points);
  validator.check_edge_or_band(final_model, edge, 30,
                               integration_settings(final_model, demos, params), r);
  a1_max_sym_eigenvalue = r.a1_max_sym_eig;
  out.a = r.a_holds;
  out.e = r.e_holds;
  out.b_rim_points = r.b_rim_points;
  out.counts = {r.b, r.c, r.c_other_side, r.d2, r.edge_points};
  out.initial_b =
      validator.check_core(initial, {}, false, 0, nullptr, nullptr, &initial_verdicts).b;
  std::vector<Eigen::Index> fresh;
  for (size_t p = 0; p < final_verdicts.failed.size(); ++p) {
    if (final_verdicts.failed[p] && !initial_verdicts.failed[p])
      fresh.push_back(static_cast<Eigen::Index>(p));
  }
  out.b_new = static_cast<long>(fresh.size());
  b_new_points.resize(demos.dim, out.b_new);
  for (size_t i = 0; i < fresh.size(); ++i)
    b_new_points.col(static_cast<Eigen::Index>(i)) = validator.check_set().points.col(fresh[i]);
  warn(r, out, warnings);
  return out;
}

CertificateReport certify(const ValidationReport& v, const ConvergenceResult& convergence) {
  CertificateReport c;
  c.b_failed = v.counts.b.failed;
  c.b_allowed = v.initial_b.failed;
  c.b_new = v.b_new;
  if (!v.a)
    c.reason = "(a) fails";
  else if (!v.e)
    c.reason = "(e) fails";
  else if (v.counts.c.failed > 0)
    c.reason = "(c) fails at " + std::to_string(v.counts.c.failed) + " plane points";
  else if (c.b_failed > c.b_allowed)
    c.reason = "(b) fails at " + std::to_string(c.b_failed) + " points, the initial model at " +
               std::to_string(c.b_allowed);
  else if (!convergence.all())
    c.reason =
        std::to_string(convergence.starts - convergence.converged) + " starts do not converge";
  c.holds = c.reason.empty();
  return c;
}

}  // namespace bmds::trainer
