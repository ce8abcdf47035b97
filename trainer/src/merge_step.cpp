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
  }
}

MergeStep::MergeStep(MixtureBuilder& builder, StabilityChecker& checker,
                     const PreprocessedDemos& demos, const TrainParameters& params, double e_max,
                     long allowed_d2)
    : builder_(builder),
      checker_(checker),
      demos_(demos),
      params_(params),
      e_max_(e_max),
      allowed_d2_(allowed_d2) {}

Verdict MergeStep::try_merge(const MergeState& now, int i, MergeState& next, Accuracy& error) {
  next.model = builder_.merge(now.model, i);
  // The error is cheaper than the checks: first.
  error = builder_.error(next.model);
  if (error.gated(params_) > e_max_) return Verdict::kAccuracy;
  return check(now, i, next);
}

Verdict MergeStep::check(const MergeState& now, int i, MergeState& next) {
  const int last = next.model.size() - 1;
  std::vector<int> planes;
  for (int k = std::max(1, i - 1); k <= std::min(last, i + 1); ++k) planes.push_back(k);
  const MergeScope scope{std::max(0, i - 1), std::min(last, i + 1)};
  // (b) may fail at no more check points than before the merge.
  const long budget = now.mesh.failed_count;
  StabilityResult r =
      checker_.check_core(next.model, planes, true, budget, &now.mesh, &scope, &next.mesh);
  if (!r.core_passed(budget)) {
    if (!r.e_holds) return Verdict::kE;
    if (!r.a_holds) return Verdict::kA;
    if (r.b.failed > budget) return Verdict::kB;
    return Verdict::kC;
  }
  next.edge = now.edge;  // warm start of the projection
  checker_.check_edge_or_band(next.model, next.edge, 6,
                              integration_settings(next.model, demos_, params_), r);
  return r.d2.failed > allowed_d2_ ? Verdict::kD2 : Verdict::kAccepted;
}

}  // namespace bmds::trainer
