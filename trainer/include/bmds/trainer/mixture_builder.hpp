// Mixtures of Algorithm 1 built from aligned sample ranges: the initial model (Eq. 13, one
// Gaussian per aligned index) and the model after merging one adjacent pair, with their error.
#pragma once

#include <map>
#include <utility>
#include <vector>

#include "bmds/trainer/accuracy.hpp"
#include "bmds/trainer/density_table.hpp"
#include "bmds/trainer/gaussian_fit.hpp"
#include "bmds/trainer/mixture.hpp"
#include "bmds/trainer/parameters.hpp"
#include "bmds/trainer/training_data.hpp"

namespace bmds::trainer {

using SampleRange = std::pair<int, int>;  ///< 0-based aligned indices, inclusive

class MixtureBuilder {
 public:
  MixtureBuilder(const PreprocessedDemos& demos, const AlignedDemos& aligned,
                 const TrainParameters& params);

  /// G^1 covers the last ~2% of the motion, G^K the first ~3%, one Gaussian per aligned index
  /// in between.
  std::vector<SampleRange> initial_ranges() const;

  /// One Gaussian per range (the first is G^1), with G^1's bias and delta set.
  Mixture build(const std::vector<SampleRange>& ranges);

  /// `model` with Gaussians i and i+1 replaced by one fitted on the union of their ranges.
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
  model::GaussianRecord fit(const SampleRange& range, bool target);
  Mixture finish(std::vector<model::GaussianRecord> gaussians);

  const AlignedDemos& aligned_;
  const TrainParameters& params_;
  FitContext fit_;
  DensityTable training_;
  double a1_radius_ = 0.0;
  std::map<int, std::pair<int, double>> raised_;  ///< range first -> (range last, scale)
  model::FieldSpec field_;
};

/// The field of the parameters: the paper's, or the smooth one with its speed cap in state units
/// (the parameter is a multiple of the demos' peak speed), and its Lyapunov function learned
/// from the demos when asked for.
model::FieldSpec field_spec(const TrainParameters& params, const PreprocessedDemos& demos);

}  // namespace bmds::trainer
