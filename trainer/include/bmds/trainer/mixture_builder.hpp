// Mixtures of Algorithm 1 built from sample ranges of a chain layout: the initial model (Eq. 13,
// one Gaussian per aligned index of each chain) and the model after merging one adjacent pair,
// with their error.
#pragma once

#include <map>
#include <utility>
#include <vector>

#include "bmds/trainer/accuracy.hpp"
#include "bmds/trainer/chain_layout.hpp"
#include "bmds/trainer/density_table.hpp"
#include "bmds/trainer/gaussian_fit.hpp"
#include "bmds/trainer/mixture.hpp"
#include "bmds/trainer/parameters.hpp"
#include "bmds/trainer/training_data.hpp"

namespace bmds::trainer {

class MixtureBuilder {
 public:
  /// `layout`: the chains of the demos' patterns (default: every demo on one chain).
  MixtureBuilder(const PreprocessedDemos& demos, const AlignedDemos& aligned,
                 const TrainParameters& params, const ChainLayout* layout = nullptr);

  /// G^1 covers the last ~2% of the motion, each chain's start Gaussian its first ~3%, one
  /// Gaussian per aligned index in between.
  std::vector<SampleRange> initial_ranges() const;

  const ChainLayout& layout() const { return layout_; }

  /// Whether Gaussians i and i+1 of `model` may merge (ChainLayout::mergeable).
  bool mergeable(const Mixture& model, int i) const {
    return layout_.mergeable(model.gaussians, i);
  }

  /// One Gaussian per range (the first is G^1), with G^1's bias and delta set.
  Mixture build(const std::vector<SampleRange>& ranges);

  /// `model` with Gaussians i and i+1 (mergeable) replaced by one fitted on the union of their
  /// ranges.
  Mixture merge(const Mixture& model, int i);

  /// Eq. 3 over the aligned samples (their densities are cached per Gaussian).
  Accuracy error(const Mixture& model);

  /// max|eig(A^1)| of the last G^1 fitted.
  double a1_radius() const { return a1_radius_; }

  /// Multiplies the Sxx regularization of the Gaussians fitted on `ranges` by `factor`. A
  /// Gaussian fitted on a range that contains some of them takes the largest of their scales.
  void raise_regularization(const std::vector<SampleRange>& ranges, double factor);

  /// The rho_x scale of a Gaussian fitted on `range` (1 unless raised).
  double rho_x_scale(const SampleRange& range) const;

  /// The ranges passed to raise_regularization, with their scales, in sample order.
  std::vector<std::pair<SampleRange, double>> raised() const;
  /// The field the mixtures are built for (its band width: the one merging runs with).
  const model::FieldSpec& field() const { return field_; }
  void set_band_width(double w) { field_.band_width = w; }

 private:
  model::GaussianRecord fit(const SampleRange& range);
  Mixture finish(std::vector<model::GaussianRecord> gaussians);

  const AlignedDemos& aligned_;
  ChainLayout layout_;
  const TrainParameters& params_;
  FitContext fit_;
  DensityTable training_;
  double a1_radius_ = 0.0;
  std::map<int, std::pair<int, double>> raised_;  ///< range first -> (range last, scale)
  model::FieldSpec field_;
};

/// The Gaussian on `range` of `layout`, fitted on ctx's data: G^1 when the range starts at 0
/// (`a1_radius` then receives max|eig(A^1)|), else on its chain's demos.
model::GaussianRecord fit_range(const FitContext& ctx, const ChainLayout& layout,
                                const SampleRange& range, double rho_x_scale,
                                double* a1_radius = nullptr);

/// The Gaussians of `layout` (G^1 first) as a mixture: G^1's bias, the tree and delta.
Mixture finish_mixture(std::vector<model::GaussianRecord> gaussians, const ChainLayout& layout,
                       double alpha, DensityTable& training, const model::FieldSpec& field);

/// The field of the parameters: the paper's, or the smooth one with its speed cap in state units
/// (the parameter is a multiple of the demos' peak speed), and its Lyapunov function learned
/// from the demos when asked for.
model::FieldSpec field_spec(const TrainParameters& params, const PreprocessedDemos& demos);

}  // namespace bmds::trainer
