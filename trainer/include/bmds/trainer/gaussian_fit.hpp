// Fitting one Gaussian of the mixture to a range of aligned samples (Eq. 13 with
// regularization), the derived quantities of Eq. 7, and the target Gaussian G^1.
#pragma once

#include <vector>

#include "bmds/model/model_file.hpp"
#include "bmds/trainer/parameters.hpp"
#include "bmds/trainer/training_data.hpp"

namespace bmds::trainer {

struct FitContext {
  const AlignedDemos& data;
  const TrainParameters& params;
  double diag;   ///< L, the demos' bounding-box diagonal
  double v_max;  ///< largest demonstrated speed
};

/// Eq. 13 over aligned indices [first, last] of `demos` (0-based; null: every demo), regularized
/// (Sxx += (rho_x L)^2 I, Svv += (rho_v v_max)^2 I), with A, B, v of Eq. 7 / Eq. 14.
/// `rho_x_scale` multiplies rho_x (the repair of an initial model raises it).
model::GaussianRecord fit_gaussian(const FitContext& ctx, int first, int last,
                                   double rho_x_scale = 1.0,
                                   const std::vector<int>* demos = nullptr);

/// G^1 over [first, last] (docs/interpretation.md, "The target Gaussian"): mu_x = 0, Sxx the
/// regularized second moment about the target, A^1 a ridge fit with the symmetric part's
/// eigenvalues clipped to <= -a1_clip max|eig|, Svx = A^1 Sxx. Its bias is set afterwards by
/// set_target_bias(). `spectral_radius` receives max|eig(A^1)| after clipping.
model::GaussianRecord fit_target_gaussian(const FitContext& ctx, int first, int last,
                                          double* spectral_radius = nullptr,
                                          double rho_x_scale = 1.0);

/// B^1 = mu_v^1 = -(N(0; mu_x^2, Sxx^2) / N(0; 0, Sxx^1)) B^2, so that the blend of the pair
/// (G^1, G^2) vanishes exactly at the target (condition (a)). G^2 is the child of G^1 (one per
/// chain of a tree) of the highest density at the target: the pair Eq. 10 picks there. With no
/// child (K = 1), B^1 = 0.
void set_target_bias(model::GaussianRecord& g1,
                     const std::vector<const model::GaussianRecord*>& children);

/// max |eigenvalue| of a square matrix.
double spectral_radius(const Eigen::MatrixXd& a);

}  // namespace bmds::trainer
