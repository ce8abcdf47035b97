#include "bmds/trainer/density_table.hpp"

#include "bmds/runtime/evaluate.hpp"

namespace bmds::trainer {

std::vector<const Eigen::VectorXd*> DensityTable::columns(
    const std::vector<model::GaussianRecord>& gaussians, const model::PackedModel& packed) {
  std::vector<const Eigen::VectorXd*> out;
  out.reserve(gaussians.size());
  const model::PackedView view = packed.view();
  for (size_t k = 0; k < gaussians.size(); ++k) {
    const auto key = std::make_pair(gaussians[k].first_sample, gaussians[k].last_sample);
    auto it = cache_.find(key);
    if (it == cache_.end()) {
      Eigen::VectorXd column(points_.cols());
      for (Eigen::Index p = 0; p < points_.cols(); ++p) {
        column[p] = log_density(view, static_cast<int>(k), points_.col(p).data());
      }
      it = cache_.emplace(key, std::move(column)).first;
    }
    out.push_back(&it->second);
  }
  return out;
}

}  // namespace bmds::trainer
