#include "bmds/trainer/repair.hpp"

#include <algorithm>
#include <set>

#include "bmds/runtime/evaluate.hpp"

namespace bmds::trainer {
namespace {

// G^k and its children: the Gaussians of the subregions before Phi^k (for a chain, Omega^(k+1)
// is driven by G^(k+1) and G^(k+2), Omega^K by G^K alone).
void add_region(const Mixture& model, int k, std::set<int>& out) {
  out.insert(k);
  for (int c : model.packed.children(k)) out.insert(c);
}

int nearest_at(const Mixture& model, const Eigen::VectorXd& x) {
  const model::PackedView view = model.view();
  std::vector<double> log_n(static_cast<size_t>(model.size()));
  for (int k = 0; k < model.size(); ++k)
    log_n[static_cast<size_t>(k)] = log_density(view, k, x.data());
  return nearest_gaussian(log_n.data(), model.size());
}

}  // namespace

std::vector<int> offending_gaussians(const Mixture& model, const StabilityChecker& checker,
                                     const MeshVerdicts& mesh, const StabilityResult& result,
                                     long b_budget, const ConvergenceResult& d1) {
  std::set<int> out;
  if (result.b.failed > b_budget) {
    const Eigen::MatrixXd& points = checker.check_set().points;
    for (size_t p = 0; p < mesh.failed.size(); ++p) {
      if (!mesh.failed[p]) continue;
      const auto ev =
          evaluate_centred(model.view(), points.col(static_cast<Eigen::Index>(p)).data());
      if (ev.region == 0) continue;
      out.insert(ev.region - 1);
      if (ev.branch > 0) out.insert(ev.branch - 1);
    }
  }
  for (int k : result.c_failed_planes) add_region(model, k, out);
  if (!result.a_holds || !result.e_holds) add_region(model, 0, out);
  for (const Eigen::VectorXd& end : d1.failed_ends) {
    const int j = nearest_at(model, end);
    if (j > 0) out.insert(model.packed.parent[static_cast<size_t>(j)]);
    add_region(model, j, out);
  }
  return {out.begin(), out.end()};
}

}  // namespace bmds::trainer
