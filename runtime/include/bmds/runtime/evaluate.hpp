// Evaluation of a BM dynamical system: Eq. 10 of the paper with its region logic, and the
// plain GMR blend of Eq. 7 for comparison. Header-only, C++17, no heap, no exceptions.
//
// The same templates run in the trainer (over its dynamic-size packed model) and in generated
// headers (over constexpr arrays), so the trainer's stability checks certify this code.
// Arithmetic is written as explicit loops in a fixed order rather than Eigen expressions: the
// order of floating-point operations is then the same on every compiler and target, which is
// what makes outputs bit-identical (together with -ffp-contract=off and portable_exp).
//
// Interpretation of Eq. 10 for a chain (docs/interpretation.md; a tree of chains generalizes
// "k + 1" to the children of G^k, see subregion()):
//   j = argmax_k N(xi; mu_x^k, Sxx^k)                       (ties: the lowest k)
//   xi in Omega^j if j = 1 or v^j . (xi - mu_x^j) <= 0, else xi in Omega^(j-1)
//   D = { xi : p(xi) >= delta },  p = (1/K) sum_k N_k        (Eq. 4, one threshold)
//   f(xi) = sum over the pair (k, k+1) of h (A xi + B), h renormalized over the pair, in Omega^k
//         = A^K xi + B^K                                     in Omega^K
//         = A^1 xi                                           outside D
// That is the kPaper form. The kSmooth form (an EXTENSION) blends the same pieces continuously
// and caps the speed: smooth_velocity() below.
#pragma once

#include <cmath>
#include <limits>

#include "bmds/runtime/model_view.hpp"
#include "bmds/runtime/portable_exp.hpp"
#include "bmds/runtime/portable_log.hpp"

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
  /// The subregion of Eq. 10's rule at xi: 1 + the 0-based index of its lower Gaussian (k in
  /// 1..K for Omega^k of a chain); 0 where f is A^1 xi alone (outside D; kSmooth: below the band).
  int region = 0;
  /// 1 + the 0-based index of the subregion's upper Gaussian (k + 1 in Omega^k of a chain); 0 at
  /// a start Gaussian's own dynamics (Omega^K) and where region is 0.
  int branch = 0;
  bool in_domain = false;  ///< xi in D
  /// The weight of the in-D formula in f: 1 in D, 0 outside the band (or outside D, kPaper).
  Scalar domain_weight = 0;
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
/// are decided without it (domain_by_max()); negligible terms are skipped and the partial sums
/// only grow, so it stops as soon as it passes. Real-time safe.
template <typename View>
inline bool in_domain(const View& model, const typename View::Scalar* log_n, int nearest) noexcept;

/// in_domain() when the largest log N_k alone decides it: 1 in D, 0 outside, -1 when the sum
/// decides. Real-time safe.
template <typename View>
inline int domain_by_max(const View& model, typename View::Scalar log_max) noexcept {
  using Scalar = typename View::Scalar;
  if (!(log_max > -std::numeric_limits<Scalar>::infinity())) return 0;  // all underflowed
  const Scalar excess = model.log_delta_k - log_max;
  if (excess <= Scalar(0)) return 1;
  // The sum is at most K (up to rounding) < exp(excess): decided without its K exps.
  if (excess > detail::log_count_bound<Scalar>(model.num_gaussians)) return 0;
  return -1;
}

template <typename View>
inline bool in_domain(const View& model, const typename View::Scalar* log_n, int nearest) noexcept {
  using Scalar = typename View::Scalar;
  const Scalar log_max = log_n[nearest];
  const int decided = domain_by_max(model, log_max);
  if (decided >= 0) return decided == 1;
  const Scalar needed = portable_exp(model.log_delta_k - log_max);
  Scalar sum = 0;
  for (int k = 0; k < model.num_gaussians; ++k) {
    const Scalar gap = log_n[k] - log_max;
    if (gap < kNegligibleLogTerm<Scalar>) continue;
    sum += portable_exp(gap);
    if (sum >= needed) return true;
  }
  return false;
}

/// The dynamics that drive a subregion: the pair of G^lower and its upstream neighbour
/// G^upper (Omega^(lower+1) of a chain, upper = lower + 1), or, at a start Gaussian, G^lower's
/// own dynamics (upper = -1: Omega^K of a chain). Indices are 0-based.
struct Subregion {
  int lower = 0;
  int upper = -1;
};

/// The subregion an evaluation reports (Evaluation::region and ::branch). Real-time safe.
template <typename Scalar, int Dim>
inline Subregion subregion_of(const Evaluation<Scalar, Dim>& e) noexcept {
  return Subregion{e.region - 1, e.branch - 1};
}

/// The subregion that contains x, given its nearest Gaussian j (Eq. 10, our reading): the pair
/// (G^parent(j), G^j) once x is past the hyperplane Phi^j, v^j.(x - mu_x^j) > 0; otherwise the
/// pair of G^j and its upstream neighbour of highest density (ties: the first), or G^j's own
/// dynamics when j is a start. G^1 has no plane. For a chain: Omega^j before Phi^j, Omega^(j-1)
/// past it. Meaningful inside D only. Real-time safe.
template <typename View>
inline Subregion subregion(const View& model, const typename View::Scalar* x,
                           const typename View::Scalar* log_n, int nearest) noexcept {
  using Scalar = typename View::Scalar;
  const int d = detail::dim_of(model);
  const int up = model.parent[nearest];
  if (up >= 0) {
    const Scalar* mu = model.mu_x + nearest * d;
    const Scalar* v = model.normal + nearest * d;
    Scalar along = 0;
    for (int i = 0; i < d; ++i) along += v[i] * (x[i] - mu[i]);
    if (along > Scalar(0)) return Subregion{up, nearest};
  }
  int best = model.first_child[nearest];
  for (int c = best; c >= 0; c = model.next_sibling[c]) {
    if (log_n[c] > log_n[best]) best = c;
  }
  return Subregion{nearest, best};
}

namespace detail {

/// The two weights of G^lower and G^upper renormalized over the pair (Eq. 7 on two Gaussians),
/// from their log densities, written as 1 / (1 + e) so that neither overflows.
template <typename Scalar>
inline void pair_weights(Scalar log_lower, Scalar log_upper, Scalar& w_lower,
                         Scalar& w_upper) noexcept {
  const Scalar gap = log_upper - log_lower;
  if (gap > Scalar(0)) {
    const Scalar e = portable_exp(-gap);
    w_upper = Scalar(1) / (Scalar(1) + e);
    w_lower = e * w_upper;
  } else {
    const Scalar e = portable_exp(gap);
    w_lower = Scalar(1) / (Scalar(1) + e);
    w_upper = e * w_lower;
  }
}

}  // namespace detail

/// The dynamics that drive subregion `region` at x, written to out[d]: G^lower's own A x + B at
/// a start; otherwise the pair G^lower, G^upper blended by their weights renormalized over the
/// pair (Eq. 7 on two Gaussians). Real-time safe.
template <typename View>
inline void region_velocity(const View& model, Subregion region, const typename View::Scalar* x,
                            const typename View::Scalar* log_n,
                            typename View::Scalar* out) noexcept {
  using Scalar = typename View::Scalar;
  const int d = detail::dim_of(model);
  if (region.upper < 0) {
    detail::affine(model, region.lower, x, true, out);
    return;
  }
  Scalar w_lo, w_hi;
  detail::pair_weights(log_n[region.lower], log_n[region.upper], w_lo, w_hi);
  Scalar f_lo[max_dim_of(View::Dim)];
  Scalar f_hi[max_dim_of(View::Dim)];
  detail::affine(model, region.lower, x, true, f_lo);
  detail::affine(model, region.upper, x, true, f_hi);
  for (int i = 0; i < d; ++i) out[i] = w_lo * f_lo[i] + w_hi * f_hi[i];
}

namespace detail {

/// Eq. 10 as the paper has it, given every log N_k(x): the subregion's dynamics inside D, the
/// globally stable A^1 xi outside. Real-time safe.
template <typename View>
inline void paper_velocity(const View& model, const typename View::Scalar* x,
                           const typename View::Scalar* log_n,
                           Evaluation<typename View::Scalar, View::Dim>& result) noexcept {
  const int nearest = nearest_gaussian(log_n, model.num_gaussians);
  result.in_domain = in_domain(model, log_n, nearest);
  if (!result.in_domain) {
    affine(model, 0, x, false, result.velocity.data());
    result.region = 0;
    return;
  }
  const Subregion region = subregion(model, x, log_n, nearest);
  result.region = region.lower + 1;
  result.branch = region.upper + 1;
  region_velocity(model, region, x, log_n, result.velocity.data());
}

/// 3 t^2 - 2 t^3 on [0, 1]: rises from 0 to 1 with zero slope at both ends, so the band's
/// blend is continuously differentiable across its two edges.
template <typename Scalar>
inline Scalar smoothstep(Scalar t) noexcept {
  if (!(t > Scalar(0))) return Scalar(0);
  if (!(t < Scalar(1))) return Scalar(1);
  return t * t * (Scalar(3) - Scalar(2) * t);
}

/// The share of G^k's weight that has passed its hyperplane, one-sided: 0 before the plane and
/// on it, 1 from 2 / plane_slope[k] past it, a smoothstep of the signed distance in between
/// (a step at the plane when the slope is 0). On Phi^k itself G^k drives only the pair before
/// it, as in the paper, so condition (c) there is the paper's.
template <typename View>
inline typename View::Scalar past_plane(const View& model, int k,
                                        const typename View::Scalar* x) noexcept {
  using Scalar = typename View::Scalar;
  if (model.parent[k] < 0) return Scalar(0);  // G^1: no plane
  const int d = dim_of(model);
  const Scalar* mu = model.mu_x + k * d;
  const Scalar* v = model.normal + k * d;
  Scalar along = 0;
  for (int i = 0; i < d; ++i) along += v[i] * (x[i] - mu[i]);
  const Scalar slope = model.plane_slope[k];
  if (slope == Scalar(0)) return along > Scalar(0) ? Scalar(1) : Scalar(0);
  return smoothstep(Scalar(0.5) * slope * along);
}

/// A Gaussian whose density is this far below the nearest one takes no part in the blend: its
/// weight would be below 1e-10 (float: 1e-7) of the total, far below what a velocity shows.
template <typename Scalar>
inline constexpr Scalar kNegligibleBlendLog = sizeof(Scalar) == 4 ? Scalar(-16) : Scalar(-23);

/// Sum of the weights of G^k's children.
template <typename View>
inline typename View::Scalar children_weight(const View& model, int k,
                                             const typename View::Scalar* weight) noexcept {
  typename View::Scalar sum = 0;
  for (int c = model.first_child[k]; c >= 0; c = model.next_sibling[c]) sum += weight[c];
  return sum;
}

/// EXTENSION (docs/interpretation.md): Eq. 10's subregion logic with its switches blended.
/// Every Gaussian's posterior h_k = N_k / sum_j N_j (the soft "nearest") is shared between the
/// subregion past its plane (the pair with its parent), with the weight past_plane(k), and the
/// subregions before it (the pairs with its children, split by their densities, or its own
/// dynamics at a start). Calls visit(region, weight) once for every subregion with a positive
/// weight (the weights sum to 1), in a fixed order; with hard planes and a one-hot posterior
/// that is Eq. 10's one subregion. Returns sum_k exp(l_k - l_max) over the Gaussians that take
/// part. Real-time safe when visit is.
template <typename View, typename Visit>
inline typename View::Scalar for_each_share(const View& model, const typename View::Scalar* x,
                                            const typename View::Scalar* log_n, int nearest,
                                            Visit&& visit) noexcept {
  using Scalar = typename View::Scalar;
  const int num_k = model.num_gaussians;
  const Scalar log_max = log_n[nearest];
  Scalar weight[View::MaxK];  // exp(l_k - l_max), 0 when negligible
  Scalar past[View::MaxK];    // past_plane(k) where weight[k] > 0
  Scalar sum = 0;
  for (int k = 0; k < num_k; ++k) {
    const Scalar gap = log_n[k] - log_max;
    weight[k] = gap < kNegligibleBlendLog<Scalar> ? Scalar(0) : portable_exp(gap);
    past[k] = weight[k] > Scalar(0) ? past_plane(model, k, x) : Scalar(0);
    sum += weight[k];
  }
  for (int k = 0; k < num_k; ++k) {
    if (!(weight[k] > Scalar(0))) continue;
    const Scalar h = weight[k] / sum;
    const int up = model.parent[k];
    if (up >= 0) {
      // The pair (G^up, G^k): G^k's share past its plane, and the part of G^up's share before
      // its plane that falls to G^k among G^up's children.
      Scalar share = h * past[k];
      if (weight[up] > Scalar(0))
        share += weight[up] / sum * (Scalar(1) - past[up]) *
                 (weight[k] / children_weight(model, up, weight));
      if (share > Scalar(0)) visit(Subregion{up, k}, share);
    }
    // G^k's share before its plane with no child to give it to: a start, or children whose
    // weights are all negligible (every pair with them is then G^k's own dynamics).
    if (children_weight(model, k, weight) == Scalar(0)) {
      const Scalar before = h * (Scalar(1) - past[k]);
      if (before > Scalar(0)) visit(Subregion{k, -1}, before);
    }
  }
  return sum;
}

/// f_D = sum over the subregions of for_each_share of weight x dynamics, into out[d]: each
/// subregion's weight is spread over its Gaussians (by the pair's weights), so that every
/// Gaussian's A^k x + B^k is evaluated once. Returns for_each_share's sum. Real-time safe.
template <typename View>
inline typename View::Scalar blended_velocity(const View& model, const typename View::Scalar* x,
                                              const typename View::Scalar* log_n, int nearest,
                                              typename View::Scalar* out) noexcept {
  using Scalar = typename View::Scalar;
  const int d = dim_of(model);
  Scalar coefficient[View::MaxK];
  for (int k = 0; k < model.num_gaussians; ++k) coefficient[k] = 0;
  const Scalar sum = for_each_share(model, x, log_n, nearest, [&](Subregion region, Scalar share) {
    if (region.upper < 0) {
      coefficient[region.lower] += share;
      return;
    }
    Scalar w_lo, w_hi;
    pair_weights(log_n[region.lower], log_n[region.upper], w_lo, w_hi);
    coefficient[region.lower] += share * w_lo;
    coefficient[region.upper] += share * w_hi;
  });
  for (int i = 0; i < d; ++i) out[i] = 0;
  Scalar f[max_dim_of(View::Dim)];
  for (int k = 0; k < model.num_gaussians; ++k) {
    if (!(coefficient[k] > Scalar(0))) continue;
    affine(model, k, x, true, f);
    for (int i = 0; i < d; ++i) out[i] += coefficient[k] * f[i];
  }
  return sum;
}

/// Rescales f to |f| <= cap (f * cap / max(cap, |f|)): a positive continuous factor, so the
/// paths of the field and where they end are unchanged; only how fast they are followed.
template <typename Scalar>
inline void cap_speed(Scalar* f, int d, Scalar cap) noexcept {
  Scalar largest = 0;  // |f| = largest * |f / largest|: no overflow for any finite f
  for (int i = 0; i < d; ++i) {
    const Scalar magnitude = f[i] < Scalar(0) ? -f[i] : f[i];
    if (magnitude > largest) largest = magnitude;
  }
  if (!(largest > Scalar(0))) return;
  Scalar sum = 0;
  for (int i = 0; i < d; ++i) sum += (f[i] / largest) * (f[i] / largest);
  const Scalar norm = largest * std::sqrt(sum);
  if (!(norm > cap)) return;
  const Scalar scale = cap / norm;
  for (int i = 0; i < d; ++i) f[i] *= scale;
}

/// EXTENSION (docs/interpretation.md): the least change of f, along P xi, after which
/// (P xi) . f <= -sigma |P xi| with sigma = descent_rate x min(1, sqrt(V) / descent_radius),
/// V = xi^T P xi. Then dV/dt = 2 (P xi) . f < 0 away from the target wherever f was zero or
/// pointed anywhere: V is a Lyapunov function of the field, and every trajectory converges.
/// Continuous in x and f; computed on x / max|x_i|, so that no finite state overflows.
/// Real-time safe.
template <typename View>
inline void descend_lyapunov(const View& model, const typename View::Scalar* x,
                             typename View::Scalar* f) noexcept {
  using Scalar = typename View::Scalar;
  const int d = dim_of(model);
  Scalar largest = 0;
  for (int i = 0; i < d; ++i) {
    const Scalar magnitude = x[i] < Scalar(0) ? -x[i] : x[i];
    if (magnitude > largest) largest = magnitude;
  }
  if (!(largest > Scalar(0))) return;  // the target: f(0) = 0 by (a)
  Scalar g[max_dim_of(View::Dim)];     // P x / largest
  Scalar gg = 0, gf = 0, v = 0;
  for (int i = 0; i < d; ++i) {
    Scalar sum = 0;
    for (int j = 0; j < d; ++j) sum += model.lyapunov[i * d + j] * (x[j] / largest);
    g[i] = sum;
    gg += sum * sum;
    gf += sum * f[i];
    v += (x[i] / largest) * sum;
  }
  if (!(gg > Scalar(0))) return;
  const Scalar norm_g = std::sqrt(gg);
  const Scalar root_v = largest * std::sqrt(v > Scalar(0) ? v : Scalar(0));
  const Scalar ramp = root_v < model.descent_radius ? root_v / model.descent_radius : Scalar(1);
  const Scalar need = gf + model.descent_rate * ramp * norm_g;
  if (!(need > Scalar(0))) return;
  const Scalar scale = need / gg;
  for (int i = 0; i < d; ++i) f[i] -= scale * g[i];
}

/// EXTENSION (docs/interpretation.md): the continuous field. Inside D, the blended Eq. 10; in
/// the band log delta - w < log p < log delta, beta f_D + (1 - beta) A^1 xi with
/// beta = smoothstep((log p - log delta + w) / w); below the band, A^1 xi (as the paper outside
/// D); then made to descend V when the model has one; then |f| capped. Real-time safe.
template <typename View>
inline void smooth_velocity(const View& model, const typename View::Scalar* x,
                            const typename View::Scalar* log_n,
                            Evaluation<typename View::Scalar, View::Dim>& result) noexcept {
  using Scalar = typename View::Scalar;
  const int d = dim_of(model);
  const int nearest = nearest_gaussian(log_n, model.num_gaussians);
  const Scalar log_max = log_n[nearest];
  Scalar* f = result.velocity.data();
  // u = log p - log delta = log_max + log sum_k exp(l_k - log_max) - log(delta K); the sum is
  // at most K, so log_max + log_count_bound(K) bounds u from above without the sum.
  const Scalar u_bound = log_max + log_count_bound<Scalar>(model.num_gaussians) - model.log_delta_k;
  Scalar beta = 0;
  for (int i = 0; i < d; ++i) f[i] = 0;
  if (log_max > -std::numeric_limits<Scalar>::infinity() && u_bound > -model.band_width) {
    // The sum over the Gaussians that take part: log p is then low by at most K e^-23 relative,
    // which moves the band's edges by as much in log p.
    const Scalar sum = blended_velocity(model, x, log_n, nearest, f);
    const Scalar u = log_max + portable_log(sum) - model.log_delta_k;
    result.in_domain = u >= Scalar(0);
    beta = result.in_domain       ? Scalar(1)
           : model.band_width > 0 ? smoothstep((u + model.band_width) / model.band_width)
                                  : Scalar(0);
    const Subregion region = subregion(model, x, log_n, nearest);
    result.region = region.lower + 1;
    result.branch = region.upper + 1;
  }
  result.domain_weight = beta;
  if (beta < Scalar(1)) {
    Scalar fallback[max_dim_of(View::Dim)];
    affine(model, 0, x, false, fallback);
    for (int i = 0; i < d; ++i) f[i] = beta * f[i] + (Scalar(1) - beta) * fallback[i];
    if (beta == Scalar(0)) result.region = result.branch = 0;
  }
  if (model.lyapunov != nullptr) descend_lyapunov(model, x, f);
  if (model.speed_cap > Scalar(0)) cap_speed(f, d, model.speed_cap);
}

}  // namespace detail

/// f(xi) for a finite, target-centred state x, given log N_k(x) for every k (as log_density
/// computes them): Eq. 10 for a kPaper view, the continuous field for kSmooth. Split from
/// evaluate() so that the trainer can cache the densities of the Gaussians a merge did not
/// change; the arithmetic is the same. Real-time safe.
template <typename View>
inline Evaluation<typename View::Scalar, View::Dim> evaluate_with_log_densities(
    const View& model, const typename View::Scalar* x,
    const typename View::Scalar* log_n) noexcept {
  Evaluation<typename View::Scalar, View::Dim> result;
  result.velocity.resize(detail::dim_of(model));
  if (model.form == FieldForm::kSmooth) {
    detail::smooth_velocity(model, x, log_n, result);
  } else {
    detail::paper_velocity(model, x, log_n, result);
    result.domain_weight = result.in_domain ? 1 : 0;
  }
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
    result.branch = model.first_child[0] + 1;  // for a tree: its first chain
    result.in_domain = true;
    result.domain_weight = 1;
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
