#include "bmds/trainer/mixture_builder.hpp"

#include <algorithm>
#include <cmath>

#include "bmds/trainer/lyapunov.hpp"

namespace bmds::trainer {

MixtureBuilder::MixtureBuilder(const PreprocessedDemos& demos, const AlignedDemos& aligned,
                               const TrainParameters& params, const ChainLayout* layout)
    : aligned_(aligned),
      layout_(layout ? *layout : one_chain(aligned.num_demos, aligned.num_samples)),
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
  for (size_t c = 0; c < layout_.chains.size(); ++c) {
    const int at = layout_.offset(static_cast<int>(c));
    for (int i = n_end; i < t - n_start; ++i) ranges.emplace_back(at + i, at + i);
    ranges.emplace_back(at + t - n_start, at + t - 1);
  }
  return ranges;
}

Mixture MixtureBuilder::build(const std::vector<SampleRange>& ranges) {
  std::vector<model::GaussianRecord> gs;
  gs.reserve(ranges.size());
  for (const SampleRange& range : ranges) gs.push_back(fit(range));
  return finish(std::move(gs));
}

Mixture MixtureBuilder::merge(const Mixture& model, int i) {
  std::vector<model::GaussianRecord> gs = model.gaussians;
  const size_t at = static_cast<size_t>(i);
  const SampleRange joined{gs[at].first_sample - 1, gs[at + 1].last_sample - 1};
  gs[at] = fit(joined);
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

model::GaussianRecord MixtureBuilder::fit(const SampleRange& range) {
  return fit_range(fit_, layout_, range, rho_x_scale(range), &a1_radius_);
}

Mixture MixtureBuilder::finish(std::vector<model::GaussianRecord> gs) {
  return finish_mixture(std::move(gs), layout_, params_.alpha, training_, field_);
}

model::GaussianRecord fit_range(const FitContext& ctx, const ChainLayout& layout,
                                const SampleRange& range, double rho_x_scale, double* a1_radius) {
  const int at = layout.offset(layout.chain_of(range.first));
  const int first = range.first - at, last = range.second - at;
  model::GaussianRecord g =
      range.first == 0 ? fit_target_gaussian(ctx, first, last, a1_radius, rho_x_scale)
                       : fit_gaussian(ctx, first, last, rho_x_scale, layout.demos_of(range));
  g.first_sample += at;
  g.last_sample += at;
  return g;
}

Mixture finish_mixture(std::vector<model::GaussianRecord> gs, const ChainLayout& layout,
                       double alpha, DensityTable& training, const model::FieldSpec& field) {
  std::vector<int> parents = layout.parents(gs);
  std::vector<const model::GaussianRecord*> children;
  for (size_t k = 1; k < gs.size(); ++k) {
    if (parents.empty() ? k == 1 : parents[k] == 0) children.push_back(&gs[k]);
  }
  set_target_bias(gs.front(), children);
  return assemble(std::move(gs), alpha, training, field, std::move(parents));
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
