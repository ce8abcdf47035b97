#include "bmds/trainer/repair.hpp"

#include <algorithm>
#include <set>

#include "bmds/runtime/evaluate.hpp"

namespace bmds::trainer {
namespace {

// Subregion Omega^(r+1) (0-based r) is driven by G^(r+1) and G^(r+2), Omega^K by G^K alone.
void add_region(int region, int num_k, std::set<int>& out) {
  out.insert(region);
  if (region + 1 < num_k) out.insert(region + 1);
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
  const int num_k = model.size();
  std::set<int> out;
  if (result.b.failed > b_budget) {
    const Eigen::MatrixXd& points = checker.check_set().points;
    for (size_t p = 0; p < mesh.failed.size(); ++p) {
      if (!mesh.failed[p]) continue;
      const auto ev =
          evaluate_centred(model.view(), points.col(static_cast<Eigen::Index>(p)).data());
      if (ev.region > 0) add_region(ev.region - 1, num_k, out);
    }
  }
  for (int k : result.c_failed_planes) add_region(k, num_k, out);
  if (!result.a_holds || !result.e_holds) add_region(0, num_k, out);
  for (const Eigen::VectorXd& end : d1.failed_ends) {
    const int j = nearest_at(model, end);
    if (j > 0) out.insert(j - 1);
    add_region(j, num_k, out);
  }
  return {out.begin(), out.end()};
}

}  // namespace bmds::trainer
