#include "bmds/trainer/mixture_builder.hpp"

#include <algorithm>
#include <cmath>

#include "bmds/trainer/lyapunov.hpp"

namespace bmds::trainer {

MixtureBuilder::MixtureBuilder(const PreprocessedDemos& demos, const AlignedDemos& aligned,
                               const TrainParameters& params)
    : aligned_(aligned),
      params_(params),
      fit_{aligned, params, demos.diag, demos.v_max},
      training_(training_points(aligned)),
      field_(field_spec(params, demos)) {}

std::vector<SampleRange> MixtureBuilder::initial_ranges() const {
  const int t = aligned_.num_samples;
  const int n_end = std::max(2, 1 + static_cast<int>(std::lround(params_.end_fraction * (t - 1))));
  const int n_start =
      std::max(2, 1 + static_cast<int>(std::lround(params_.start_fraction * (t - 1))));
  std::vector<SampleRange> ranges{{0, n_end - 1}};
  for (int i = n_end; i < t - n_start; ++i) ranges.emplace_back(i, i);
  ranges.emplace_back(t - n_start, t - 1);
  return ranges;
}

Mixture MixtureBuilder::build(const std::vector<SampleRange>& ranges) {
  std::vector<model::GaussianRecord> gs;
  gs.reserve(ranges.size());
  for (size_t k = 0; k < ranges.size(); ++k) gs.push_back(fit(ranges[k], k == 0));
  return finish(std::move(gs));
}

Mixture MixtureBuilder::merge(const Mixture& model, int i) {
  std::vector<model::GaussianRecord> gs = model.gaussians;
  const size_t at = static_cast<size_t>(i);
  const SampleRange joined{gs[at].first_sample - 1, gs[at + 1].last_sample - 1};
  gs[at] = fit(joined, i == 0);
  gs.erase(gs.begin() + i + 1);
  return finish(std::move(gs));
}

Accuracy MixtureBuilder::error(const Mixture& model) {
  return accuracy(model, aligned_, training_, params_);
}

void MixtureBuilder::raise_regularization(const std::vector<SampleRange>& ranges, double factor) {
  for (const SampleRange& r : ranges) {
    auto it = raised_.emplace(r.first, std::make_pair(r.second, 1.0)).first;
    it->second.second *= factor;
    training_.forget(r.first + 1, r.second + 1);
  }
}

double MixtureBuilder::rho_x_scale(const SampleRange& range) const {
  double scale = 1.0;
  for (auto it = raised_.lower_bound(range.first);
       it != raised_.end() && it->second.first <= range.second; ++it) {
    scale = std::max(scale, it->second.second);
  }
  return scale;
}

std::vector<std::pair<SampleRange, double>> MixtureBuilder::raised() const {
  std::vector<std::pair<SampleRange, double>> out;
  for (const auto& [first, rest] : raised_) out.push_back({{first, rest.first}, rest.second});
  return out;
}

model::GaussianRecord MixtureBuilder::fit(const SampleRange& range, bool target) {
  const double scale = rho_x_scale(range);
  if (!target) return fit_gaussian(fit_, range.first, range.second, scale);
  return fit_target_gaussian(fit_, range.first, range.second, &a1_radius_, scale);
}

Mixture MixtureBuilder::finish(std::vector<model::GaussianRecord> gs) {
  set_target_bias(gs.front(), gs.size() > 1 ? &gs[1] : nullptr);
  return assemble(std::move(gs), params_.alpha, training_, field_);
}

model::FieldSpec field_spec(const TrainParameters& params, const PreprocessedDemos& demos) {
  model::FieldSpec field;
  field.smooth = params.smooth_field;
  if (field.smooth) {
    field.band_width = params.band_width;
    field.plane_softness = params.plane_softness;
    field.speed_cap = params.speed_cap * demos.v_max;
  }
  if (field.smooth && params.lyapunov.value_or(false)) {
    field.lyapunov = learn_lyapunov(demos);
    field.descent_rate = params.descent_rate * demos.v_max;
    field.descent_radius = params.descent_radius * demos.diag;
  }
  return field;
}

}  // namespace bmds::trainer
