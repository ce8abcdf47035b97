// The band width w of the smooth field (EXTENSION, docs/interpretation.md), chosen per model
// from the data: leave-one-demonstration-out (LODO) validation error for every candidate width,
// then the widths in order of that error until one passes the band's certificate.
#pragma once

#include <vector>

#include "bmds/trainer/convergence.hpp"
#include "bmds/trainer/mixture.hpp"
#include "bmds/trainer/mixture_builder.hpp"
#include "bmds/trainer/parameters.hpp"
#include "bmds/trainer/stability.hpp"
#include "bmds/trainer/training_data.hpp"
#include "bmds/trainer/training_report.hpp"

namespace bmds::trainer {

/// LODO error of each width: for every demo j, each Gaussian of `model` is refit (Eq. 13; G^1
/// by its construction; the regularization `builder` gives its range) on the other demos'
/// aligned samples of its sample range, delta is taken
/// from their training points, and the error is the RMSE of f against demo j's velocities at
/// its samples that move at >= 1% of the peak speed (LASA's form: mean of |v - f| / sqrt(d)).
/// The structure (the merges) was chosen with demo j: only the fit is left-out. A demo alone on
/// its chain of a tree is not left out (nothing would fit its chain). Needs >= 2 demos.
std::vector<double> lodo_errors(const Mixture& model, const MixtureBuilder& builder,
                                const PreprocessedDemos& demos, const AlignedDemos& aligned,
                                const TrainParameters& params, const std::vector<double>& widths);

/// The width merging runs with: the widest candidate (params.band_widths) from which every
/// trajectory of `initial` converges, else params.band_width. Merging at a wide band keeps (g)
/// and convergence at the widths whose LODO error is mostly the lowest; merged at a narrow band,
/// a model often fails (g) at the wide ones afterwards.
double merging_band_width(Mixture initial, const PreprocessedDemos& demos,
                          const TrainParameters& params,
                          const std::vector<Eigen::VectorXd>& starts);

/// Sets model.packed.field.band_width to the candidate of lowest LODO error that passes (g) on
/// `band_points` band points of `checker` and converges from every one of `starts` at half the
/// merges' Euler step; `convergence` becomes that check's result (it stops at the first start
/// that fails). When none passes, the width the model was merged with stays, and so does
/// `convergence` unless this check of that width failed (then the failure is what the
/// certificate sees). With one demo, the widths are tried from the widest down.
BandReport select_band(Mixture& model, const MixtureBuilder& builder,
                       const PreprocessedDemos& demos, const AlignedDemos& aligned,
                       const TrainParameters& params, const StabilityChecker& checker,
                       const std::vector<Eigen::VectorXd>& starts, ConvergenceResult& convergence);

}  // namespace bmds::trainer
