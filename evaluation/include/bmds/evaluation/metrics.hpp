// Accuracy metrics of the benchmark. Formulas and sources: docs/metrics.md. Matrices are
// d x N, one column per sample. Every function throws std::invalid_argument on shape mismatch
// or empty input.
#pragma once

#include <Eigen/Core>

namespace bmds::evaluation {

/// Weights of the velocity error of Eq. 3/12 of the paper (r = 0.6, q = 0.4, eps = 1e-4).
struct EbarWeights {
  double r = 0.6;
  double q = 0.4;
  double eps = 1e-4;
  /// Not in the paper: samples whose demonstrated speed is below this are left out (0: none).
  /// LASA demos start and end at rest, where the q term divides by |v|^2 + eps ~ 1e-4.
  double min_speed = 0.0;
};

/// Per-sample term of Eq. 3: r (1 - v.w / (|v||w| + eps))^2 + q |v - w|^2 / (|v|^2 + eps),
/// v the demonstrated velocity, w the model's.
double ebar_term(const Eigen::VectorXd& v, const Eigen::VectorXd& w, const EbarWeights& p);

/// Eq. 3/12 as the paper writes it: (1/T) sum_t sqrt(term_t) (mean of square roots).
double ebar_mean_of_roots(const Eigen::MatrixXd& demo_vel, const Eigen::MatrixXd& model_vel,
                          const EbarWeights& p = {});

/// The other reading of Eq. 3: sqrt((1/T) sum_t term_t) (root of the mean).
double ebar_root_of_mean(const Eigen::MatrixXd& demo_vel, const Eigen::MatrixXd& model_vel,
                         const EbarWeights& p = {});

/// sqrt((1/N) sum_t |v_t - w_t|^2).
double velocity_rmse(const Eigen::MatrixXd& demo_vel, const Eigen::MatrixXd& model_vel);

/// (1/N) sum_t |v_t - w_t| / sqrt(d): the "RMSE" of the LASA group's evaluation scripts.
double velocity_rmse_lasa(const Eigen::MatrixXd& demo_vel, const Eigen::MatrixXd& model_vel);

/// e_dot = (1/N') sum_t |1 - v.w / (|v||w|)| over the N' samples where both are non-zero.
double cosine_error(const Eigen::MatrixXd& demo_vel, const Eigen::MatrixXd& model_vel);

/// Dynamic time warping with Euclidean local cost.
struct DtwResult {
  double cumulative = 0.0;  ///< sum of the local costs along the optimal warping path
  int path_length = 0;      ///< number of pairs on that path
  double per_length() const { return cumulative / path_length; }
};
DtwResult dtw_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// Swept error area (2-D): sum over t of the area of the quadrilateral a_t, a_t+1, b_t+1, b_t;
/// a and b must have the same number of (time-aligned) samples.
double swept_error_area(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// Discrete Frechet distance (Eiter & Mannila 1994).
double frechet_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// Resamples a path to `count` columns by linear interpolation at the fractional index
/// i (N-1)/(count-1); used to time-align a roll-out with a demonstration.
Eigen::MatrixXd resample_linear(const Eigen::MatrixXd& path, int count);

}  // namespace bmds::evaluation
