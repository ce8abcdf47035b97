#include "bmds/trainer/density_table.hpp"

#include "bmds/runtime/evaluate.hpp"
#include "bmds/trainer/parallel_parts.hpp"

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
      // Each point on its own, in parts on every core; 2-D at the static dimension (same bits).
      Eigen::VectorXd column(points_.cols());
      model::with_static_dim(view, [&](const auto& v) {
        const auto fill = [&](int, long begin, long end) {
          for (Eigen::Index p = begin; p < end; ++p)
            column[p] = log_density(v, static_cast<int>(k), points_.col(p).data());
        };
        for_parts(points_.cols(), parts_for(points_.cols(), 8192), fill);
      });
      it = cache_.emplace(key, std::move(column)).first;
    }
    out.push_back(&it->second);
  }
  return out;
}

}  // namespace bmds::trainer
