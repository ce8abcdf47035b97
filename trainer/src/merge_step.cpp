#include "bmds/trainer/merge_step.hpp"

#include <algorithm>

namespace bmds::trainer {

void count_rejection(Verdict verdict, RejectionCounts& counts) {
  switch (verdict) {
    case Verdict::kAccepted:
      break;
    case Verdict::kAccuracy:
      ++counts.accuracy;
      break;
    case Verdict::kA:
      ++counts.a;
      break;
    case Verdict::kB:
      ++counts.b;
      break;
    case Verdict::kC:
      ++counts.c;
      break;
    case Verdict::kD2:
      ++counts.d2;
      break;
    case Verdict::kE:
      ++counts.e;
      break;
    case Verdict::kConvergence:
      ++counts.convergence;
      break;
  }
}

MergeStep::MergeStep(MixtureBuilder& builder, StabilityChecker& checker,
                     const PreprocessedDemos& demos, const TrainParameters& params, double e_max,
                     long allowed_d2, const std::vector<Eigen::VectorXd>& failed_starts)
    : builder_(builder),
      checker_(checker),
      demos_(demos),
      params_(params),
      e_max_(e_max),
      allowed_d2_(allowed_d2),
      failed_starts_(failed_starts) {}

Verdict MergeStep::try_merge(const MergeState& now, int i, MergeState& next, Accuracy& error) {
  next.model = builder_.merge(now.model, i);
  // The error is cheaper than the checks: first.
  error = builder_.error(next.model);
  if (error.gated(params_) > e_max_) return Verdict::kAccuracy;
  return check(now, i, next);
}

namespace {

// The Gaussians a merge into G^i changes the subregions of: G^i, its parent and its children
// (for a chain: i - 1, i, i + 1).
MergeScope merge_scope(const Mixture& model, int i) {
  MergeScope scope{model.packed.children(i), i};
  scope.gaussians.push_back(i);
  const int up = model.packed.parent[static_cast<size_t>(i)];
  if (up >= 0) scope.gaussians.push_back(up);
  std::sort(scope.gaussians.begin(), scope.gaussians.end());
  return scope;
}

}  // namespace

// The checks of the whole field: (d2) on D's edge, or the band, and the trajectories from the
// starts where the final convergence check failed before: that failure is then found at the merge
// that causes it, not by undoing merges at the end.
Verdict MergeStep::check_whole_field(const Mixture& model, EdgeVerdicts& edge) const {
  const IntegrationSettings integration = integration_settings(model, demos_, params_);
  StabilityResult r;
  checker_.check_edge_or_band(model, edge, 6, integration, r);
  if (r.d2.failed > allowed_d2_) return Verdict::kD2;
  if (!simulate(model, failed_starts_, integration, true).all()) return Verdict::kConvergence;
  return Verdict::kAccepted;
}

Verdict MergeStep::check(const MergeState& now, int i, MergeState& next) {
  const MergeScope scope = merge_scope(next.model, i);
  std::vector<int> planes;  // G^1 has none
  for (int k : scope.gaussians) {
    if (k > 0) planes.push_back(k);
  }
  // (b) may fail at no more check points than before the merge.
  const long budget = now.mesh.failed_count;
  const StabilityResult r =
      checker_.check_core(next.model, planes, true, budget, &now.mesh, &scope, &next.mesh);
  if (!r.core_passed(budget)) {
    if (!r.e_holds) return Verdict::kE;
    if (!r.a_holds) return Verdict::kA;
    if (r.b.failed > budget) return Verdict::kB;
    return Verdict::kC;
  }
  next.edge = now.edge;  // warm start of the projection
  return check_whole_field(next.model, next.edge);
}

}  // namespace bmds::trainer
