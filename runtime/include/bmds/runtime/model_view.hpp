// The data a BM model needs at run time, as a read-only view over flat arrays.
//
// One layout serves both producers: the trainer packs its (dynamic-size) Gaussians into
// heap storage of its own and hands out a view, the code generator emits `inline constexpr` arrays
// and a constexpr view over them. The evaluator (evaluate.hpp) only ever sees this view, so the
// trainer certifies exactly the arithmetic that ships.
//
// All arrays are row-major and in target-centred coordinates. G^1 (index 0) sits at the target;
// the Gaussians form a tree rooted at G^1 (`parent`, `first_child`, `next_sibling`): one chain
// G^1 ... G^K per demonstrated pattern, so a single pattern is the paper's chain, parent(k) =
// k - 1, G^K at the start.
#pragma once

#include <Eigen/Core>
#include <type_traits>

namespace bmds {

/// Version of the runtime's data layout; generated headers static_assert against it.
inline constexpr int kRuntimeFormatVersion = 3;

/// Which field the view describes (docs/interpretation.md).
enum class FieldForm : unsigned char {
  /// Eq. 10 as the paper has it: hard subregions, f = A^1 xi outside D, no speed limit.
  kPaper = 0,
  /// EXTENSION: Eq. 10's subregions and D's edge blended smoothly (a continuous field), then
  /// rescaled to |f| <= speed_cap.
  kSmooth = 1,
};

/// Largest state dimension the project supports (2-D handwriting up to 12 joints).
inline constexpr int kMaxDim = 12;

/// Compile-time capacity of a dimension: itself when fixed, kMaxDim when Eigen::Dynamic.
constexpr int max_dim_of(int dim) {
  return dim == Eigen::Dynamic ? kMaxDim : dim;
}

/// State/velocity vector type: fixed-size when Dim is fixed, otherwise a dynamic-size vector
/// with a compile-time maximum (no heap either way).
template <typename Scalar, int Dim>
using StateVector = Eigen::Matrix<Scalar, Dim, 1, Eigen::ColMajor, max_dim_of(Dim), 1>;

/// Read-only view of a BM model. `Dim` may be Eigen::Dynamic (trainer) or fixed (generated).
/// `MaxK` bounds the number of Gaussians so that the evaluator's scratch lives on the stack.
template <typename Scalar_, int Dim_, int MaxK_>
struct ModelView {
  using Scalar = Scalar_;
  static constexpr int Dim = Dim_;
  static constexpr int MaxK = MaxK_;

  int dim;                  ///< d; equals Dim when Dim is fixed
  int num_gaussians;        ///< K, 1 <= K <= MaxK
  const Scalar* target;     ///< [d] xi*, in the original coordinates
  const Scalar* mu_x;       ///< [K][d] position means mu_x^k
  const Scalar* inv_chol;   ///< [K][d][d] W^k = L^-1 with Sxx^k = L L^T (lower triangular)
  const Scalar* log_norm;   ///< [K] log of N's normalizer: -d/2 log(2 pi) - log det L
  const Scalar* A;          ///< [K][d][d] A^k = Svx^k (Sxx^k)^-1 (Eq. 7)
  const Scalar* B;          ///< [K][d] B^k = mu_v^k - A^k mu_x^k (Eq. 7)
  const Scalar* normal;     ///< [K][d] v^k, unit normal of the hyperplane Phi^k (Eq. 14)
  Scalar log_delta_k;       ///< log(delta) + log(K): xi is in D iff log sum_k N_k >= this
  const int* parent;        ///< [K] the next Gaussian towards the target; -1 for G^1
  const int* first_child;   ///< [K] the first Gaussian whose parent this is; -1: none (a start)
  const int* next_sibling;  ///< [K] the next Gaussian with the same parent; -1: none
  FieldForm form;
  /// kSmooth: the band below D's edge, in log p, over which f turns from Eq. 10 into A^1 xi.
  Scalar band_width;
  /// kSmooth: [K] slope of G^k's plane blend, 1 / (softness x std of Sxx^k along v^k); 0: a
  /// hard plane (as the paper). Unused for G^1, which has no plane.
  const Scalar* plane_slope;
  /// kSmooth: |f| is scaled down to at most this (a positive rescaling: paths unchanged).
  Scalar speed_cap;
  /// kSmooth: [d][d] P of a Lyapunov function V = xi^T P xi (symmetric positive definite) that
  /// f is made to descend everywhere; nullptr: none.
  const Scalar* lyapunov;
  /// kSmooth with lyapunov: f's component along -P xi / |P xi| is at least descent_rate x
  /// min(1, sqrt(V) / descent_radius).
  Scalar descent_rate;
  Scalar descent_radius;
};

/// The same model data through another view type of the same scalar (e.g. the trainer's
/// dynamic view as a fixed-dimension one); the caller checks that dim and K fit. Real-time safe.
template <typename To, typename From>
constexpr To view_as(const From& v) noexcept {
  static_assert(std::is_same_v<typename To::Scalar, typename From::Scalar>, "same scalar type");
  return To{v.dim,
            v.num_gaussians,
            v.target,
            v.mu_x,
            v.inv_chol,
            v.log_norm,
            v.A,
            v.B,
            v.normal,
            v.log_delta_k,
            v.parent,
            v.first_child,
            v.next_sibling,
            v.form,
            v.band_width,
            v.plane_slope,
            v.speed_cap,
            v.lyapunov,
            v.descent_rate,
            v.descent_radius};
}

}  // namespace bmds
