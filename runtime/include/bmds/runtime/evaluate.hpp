// Evaluation of a BM dynamical system: Eq. 10 of the paper with its region logic, and the
// plain GMR blend of Eq. 7 for comparison. Header-only, C++17, no heap, no exceptions.
//
// The same templates run in the trainer (over its dynamic-size packed model) and in generated
// headers (over constexpr arrays), so the trainer's stability checks certify this code.
// Arithmetic is written as explicit loops in a fixed order rather than Eigen expressions: the
// order of floating-point operations is then the same on every compiler and target, which is
// what makes outputs bit-identical (together with -ffp-contract=off and portable_exp).
//
// Interpretation of Eq. 10 (docs/interpretation.md):
//   j = argmax_k N(xi; mu_x^k, Sxx^k)                       (ties: the lowest k)
//   xi in Omega^j if j = 1 or v^j . (xi - mu_x^j) <= 0, else xi in Omega^(j-1)
//   D = { xi : p(xi) >= delta },  p = (1/K) sum_k N_k        (Eq. 4, one threshold)
//   f(xi) = sum over the pair (k, k+1) of h (A xi + B), h renormalized over the pair, in Omega^k
//         = A^K xi + B^K                                     in Omega^K
//         = A^1 xi                                           outside D
#pragma once

#include <limits>

#include "bmds/runtime/model_view.hpp"
#include "bmds/runtime/portable_exp.hpp"

namespace bmds {

/// Outcome of an evaluation. Anything but kOk comes with a zero velocity.
enum class Status : unsigned char {
  kOk = 0,
  kNonFiniteState = 1,    ///< the state had a NaN or an infinity
  kTooManyGaussians = 2,  ///< the view's K exceeds its MaxK (a malformed view)
  kNonFiniteResult = 3,   ///< the state was finite, f overflowed (a state far beyond the model)
};

/// Velocity plus where it came from.
template <typename Scalar, int Dim>
struct Evaluation {
  StateVector<Scalar, Dim> velocity;
  int region = 0;          ///< k in 1..K when xi is in Omega^k; 0 outside D (fallback A^1 xi)
  bool in_domain = false;  ///< xi in D
  Status status = Status::kOk;
};

namespace detail {

template <typename Scalar>
inline bool is_finite(Scalar value) noexcept {
  return (value - value) == Scalar(0);  // false for NaN and +-inf; needs IEEE semantics
}

/// The model's dimension, as a compile-time constant when the view has one.
template <typename View>
inline int dim_of(const View& model) noexcept {
  return View::Dim == Eigen::Dynamic ? model.dim : View::Dim;
}

/// An upper bound of log(K) with a margin, from integers only (no libm): ceil(log2 K) ln 2
/// + 1e-3. When log(delta K) - log N_max exceeds it, the domain test's sum (K terms, each <= 1
/// up to rounding; rounding error far below the margin even for K = 2048 in float) cannot
/// reach exp(excess), so skipping the sum decides exactly as computing it would.
template <typename Scalar>
inline Scalar log_count_bound(int count) noexcept {
  int bits = 0;
  while (bits < 30 && (1 << bits) < count) ++bits;
  return static_cast<Scalar>(bits) * Scalar(0.6931471805599453) + Scalar(1e-3);
}

/// A finite velocity, or kNonFiniteResult with a zero velocity: states so far out that A^k xi
/// overflows never reach the caller as inf/NaN. Real-time safe.
template <typename Scalar, int Dim>
inline Evaluation<Scalar, Dim> finite_or_refused(Evaluation<Scalar, Dim> result) noexcept {
  for (int i = 0; i < static_cast<int>(result.velocity.size()); ++i) {
    if (!is_finite(result.velocity[i])) {
      result.velocity.setZero();
      result.status = Status::kNonFiniteResult;
      return result;
    }
  }
  return result;
}

/// out = A^k x (+ B^k when with_bias). Real-time safe.
template <typename View>
inline void affine(const View& model, int k, const typename View::Scalar* x, bool with_bias,
                   typename View::Scalar* out) noexcept {
  using Scalar = typename View::Scalar;
  const int d = dim_of(model);
  const Scalar* a = model.A + k * d * d;
  for (int i = 0; i < d; ++i) {
    Scalar acc = with_bias ? model.B[k * d + i] : Scalar(0);
    for (int j = 0; j < d; ++j) acc += a[i * d + j] * x[j];
    out[i] = acc;
  }
}

}  // namespace detail

/// log N(x; mu_x^k, Sxx^k) for a target-centred x, through the stored inverse Cholesky factor:
/// log_norm^k - |W^k (x - mu_x^k)|^2 / 2. Never NaN for finite x (overflow gives -inf).
/// Real-time safe.
template <typename View>
inline typename View::Scalar log_density(const View& model, int k,
                                         const typename View::Scalar* x) noexcept {
  using Scalar = typename View::Scalar;
  const int d = detail::dim_of(model);
  const Scalar* mu = model.mu_x + k * d;
  const Scalar* w = model.inv_chol + k * d * d;
  Scalar diff[max_dim_of(View::Dim)];
  for (int i = 0; i < d; ++i) diff[i] = x[i] - mu[i];
  Scalar quad = 0;
  for (int i = 0; i < d; ++i) {
    Scalar y = 0;
    for (int j = 0; j <= i; ++j) y += w[i * d + j] * diff[j];
    quad += y * y;
  }
  return model.log_norm[k] - Scalar(0.5) * quad;
}

/// Index (0-based) of the Gaussian nearest to x in density, argmax_k log N_k (ties: lowest k).
/// Real-time safe.
template <typename Scalar>
inline int nearest_gaussian(const Scalar* log_n, int num_k) noexcept {
  int nearest = 0;
  for (int k = 1; k < num_k; ++k) {
    if (log_n[k] > log_n[nearest]) nearest = k;
  }
  return nearest;
}

/// Terms of a log-sum-exp this far below the maximum are skipped: each adds less than
/// exp(-40) ~ 4e-18 (float: exp(-20) ~ 2e-9) to a sum >= 1, i.e. rounding noise. The rule is
/// part of how D is evaluated, and the same code runs in the trainer and on every target.
template <typename Scalar>
inline constexpr Scalar kNegligibleLogTerm = sizeof(Scalar) == 4 ? Scalar(-20) : Scalar(-40);

/// Whether x is in D = {p >= delta} (Eq. 4 and 10), given every log N_k(x):
/// sum_k exp(l_k - l_max) >= exp(log_delta_k - l_max). The sum lies in [1, K], so most states
/// are decided without it; negligible terms are skipped and the partial sums only grow, so it
/// stops as soon as it passes. Real-time safe.
template <typename View>
inline bool in_domain(const View& model, const typename View::Scalar* log_n, int nearest) noexcept {
  using Scalar = typename View::Scalar;
  const Scalar log_max = log_n[nearest];
  if (!(log_max > -std::numeric_limits<Scalar>::infinity())) return false;  // all underflowed
  const Scalar excess = model.log_delta_k - log_max;
  if (excess <= Scalar(0)) return true;
  // The sum is at most K (up to rounding) < exp(excess): decided without its K exps.
  if (excess > detail::log_count_bound<Scalar>(model.num_gaussians)) return false;
  const Scalar needed = portable_exp(excess);
  Scalar sum = 0;
  for (int k = 0; k < model.num_gaussians; ++k) {
    const Scalar gap = log_n[k] - log_max;
    if (gap < kNegligibleLogTerm<Scalar>) continue;
    sum += portable_exp(gap);
    if (sum >= needed) return true;
  }
  return false;
}

/// The subregion (0-based: Omega^(k+1) for return value k) that contains x, given its nearest
/// Gaussian j: Omega^j unless x is already past the hyperplane Phi^j, v^j.(x - mu_x^j) > 0,
/// in which case Omega^(j-1). Meaningful inside D only. Real-time safe.
template <typename View>
inline int subregion(const View& model, const typename View::Scalar* x, int nearest) noexcept {
  using Scalar = typename View::Scalar;
  if (nearest == 0) return 0;
  const int d = detail::dim_of(model);
  const Scalar* mu = model.mu_x + nearest * d;
  const Scalar* v = model.normal + nearest * d;
  Scalar along = 0;
  for (int i = 0; i < d; ++i) along += v[i] * (x[i] - mu[i]);
  return along > Scalar(0) ? nearest - 1 : nearest;
}

/// The dynamics that drive subregion `region` (0-based) at x, written to out[d]:
/// Omega^K: A^K x + B^K; Omega^k: the pair G^k, G^(k+1) blended by their weights renormalized
/// over the pair (Eq. 7 on two Gaussians). Real-time safe.
template <typename View>
inline void region_velocity(const View& model, int region, const typename View::Scalar* x,
                            const typename View::Scalar* log_n,
                            typename View::Scalar* out) noexcept {
  using Scalar = typename View::Scalar;
  const int d = detail::dim_of(model);
  if (region == model.num_gaussians - 1) {
    detail::affine(model, region, x, true, out);
    return;
  }
  const Scalar gap = log_n[region + 1] - log_n[region];
  Scalar w_lo, w_hi;  // weights of G^k and G^(k+1)
  if (gap > Scalar(0)) {
    const Scalar e = portable_exp(-gap);
    w_hi = Scalar(1) / (Scalar(1) + e);
    w_lo = e * w_hi;
  } else {
    const Scalar e = portable_exp(gap);
    w_lo = Scalar(1) / (Scalar(1) + e);
    w_hi = e * w_lo;
  }
  Scalar f_lo[max_dim_of(View::Dim)];
  Scalar f_hi[max_dim_of(View::Dim)];
  detail::affine(model, region, x, true, f_lo);
  detail::affine(model, region + 1, x, true, f_hi);
  for (int i = 0; i < d; ++i) out[i] = w_lo * f_lo[i] + w_hi * f_hi[i];
}

/// Eq. 10 for a finite, target-centred state x, given log N_k(x) for every k (as log_density
/// computes them). Split from evaluate() so that the trainer can cache the densities of the
/// Gaussians a merge did not change; the arithmetic is the same. Real-time safe.
template <typename View>
inline Evaluation<typename View::Scalar, View::Dim> evaluate_with_log_densities(
    const View& model, const typename View::Scalar* x,
    const typename View::Scalar* log_n) noexcept {
  Evaluation<typename View::Scalar, View::Dim> result;
  result.velocity.resize(detail::dim_of(model));
  const int nearest = nearest_gaussian(log_n, model.num_gaussians);
  result.in_domain = in_domain(model, log_n, nearest);
  if (!result.in_domain) {  // outside D: the globally stable fallback A^1 xi
    detail::affine(model, 0, x, false, result.velocity.data());
    result.region = 0;
    return result;
  }
  const int region = subregion(model, x, nearest);
  result.region = region + 1;
  region_velocity(model, region, x, log_n, result.velocity.data());
  return result;
}

/// Eq. 10 for a target-centred state, without the exact-target shortcut of evaluate(); the
/// trainer uses it to check condition (a) on the blend itself. Real-time safe.
template <typename View>
inline Evaluation<typename View::Scalar, View::Dim> evaluate_centred(
    const View& model, const typename View::Scalar* x) noexcept {
  using Scalar = typename View::Scalar;
  const int d = detail::dim_of(model);
  Evaluation<Scalar, View::Dim> result;
  result.velocity.setZero(d);
  if (model.num_gaussians < 1 || model.num_gaussians > View::MaxK) {
    result.status = Status::kTooManyGaussians;
    return result;
  }
  for (int i = 0; i < d; ++i) {
    if (!detail::is_finite(x[i])) {
      result.status = Status::kNonFiniteState;
      return result;
    }
  }
  Scalar log_n[View::MaxK];
  for (int k = 0; k < model.num_gaussians; ++k) log_n[k] = log_density(model, k, x);
  return detail::finite_or_refused(evaluate_with_log_densities(model, x, log_n));
}

/// xi_dot = f(xi) of Eq. 10 for a state in the original coordinates. Exactly at the target the
/// velocity is exactly 0 (G^1 makes the blend vanish there; rounding would leave ~1e-17).
/// A NaN/Inf state gives Status::kNonFiniteState, a finite state whose f overflows
/// Status::kNonFiniteResult, both with a zero velocity. Real-time safe.
template <typename View>
inline Evaluation<typename View::Scalar, View::Dim> evaluate(
    const View& model, const StateVector<typename View::Scalar, View::Dim>& xi) noexcept {
  using Scalar = typename View::Scalar;
  const int d = detail::dim_of(model);
  Scalar x[max_dim_of(View::Dim)];
  bool at_target = true;
  for (int i = 0; i < d; ++i) {
    x[i] = xi[i] - model.target[i];
    at_target = at_target && x[i] == Scalar(0);
  }
  if (at_target) {
    Evaluation<Scalar, View::Dim> result;
    result.velocity.setZero(d);
    result.region = 1;
    result.in_domain = true;
    return result;
  }
  return evaluate_centred(model, x);
}

/// The plain GMR blend of Eq. 7 over all K Gaussians (no region logic, not globally stable):
/// f = sum_k h^k(xi) (A^k xi + B^k). For comparison only. Real-time safe.
template <typename View>
inline Evaluation<typename View::Scalar, View::Dim> evaluate_gmr(
    const View& model, const StateVector<typename View::Scalar, View::Dim>& xi) noexcept {
  using Scalar = typename View::Scalar;
  const int d = detail::dim_of(model);
  Evaluation<Scalar, View::Dim> result;
  result.velocity.setZero(d);
  if (model.num_gaussians < 1 || model.num_gaussians > View::MaxK) {
    result.status = Status::kTooManyGaussians;
    return result;
  }
  Scalar x[max_dim_of(View::Dim)];
  for (int i = 0; i < d; ++i) {
    x[i] = xi[i] - model.target[i];
    if (!detail::is_finite(x[i])) {
      result.status = Status::kNonFiniteState;
      return result;
    }
  }
  Scalar log_n[View::MaxK];
  Scalar log_max = -std::numeric_limits<Scalar>::infinity();
  for (int k = 0; k < model.num_gaussians; ++k) {
    log_n[k] = log_density(model, k, x);
    if (log_n[k] > log_max) log_max = log_n[k];
  }
  result.region = 0;
  result.in_domain = true;
  if (!(log_max > -std::numeric_limits<Scalar>::infinity())) {  // every density underflowed
    detail::affine(model, 0, x, false, result.velocity.data());
    return detail::finite_or_refused(result);
  }
  Scalar sum = 0;
  for (int k = 0; k < model.num_gaussians; ++k) {
    log_n[k] = portable_exp(log_n[k] - log_max);  // reuse as unnormalized weights
    sum += log_n[k];
  }
  Scalar f_k[max_dim_of(View::Dim)];
  for (int k = 0; k < model.num_gaussians; ++k) {
    detail::affine(model, k, x, true, f_k);
    const Scalar h = log_n[k] / sum;
    for (int i = 0; i < d; ++i) result.velocity[i] += h * f_k[i];
  }
  return detail::finite_or_refused(result);
}

}  // namespace bmds
