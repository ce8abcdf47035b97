// Condition (b) of Theorem 1 at one point, as the trainer reads it (docs/interpretation.md):
// the one formula behind the trainer's checks, the model validator and the runtime's tests.
#pragma once

#include <cmath>

#include "bmds/runtime/evaluate.hpp"

namespace bmds::model {

/// The value of condition (b), which must be > 0, and its magnitude scale (for tolerances).
template <typename Scalar>
struct ConditionB {
  Scalar value = 0;
  Scalar scale = 0;
};

namespace detail {

/// (x - mu_x^k)^T (Sxx^k)^-1 f through the inverse Cholesky factor W^k: (W (x - mu)) . (W f);
/// *scale gets |W (x - mu)| |W f|.
template <typename View>
typename View::Scalar mahalanobis_rate(const View& view, int k, const typename View::Scalar* x,
                                       const typename View::Scalar* f,
                                       typename View::Scalar* scale) {
  using Scalar = typename View::Scalar;
  const int d = View::Dim == Eigen::Dynamic ? view.dim : View::Dim;
  const Scalar* w = view.inv_chol + k * d * d;
  const Scalar* mu = view.mu_x + k * d;
  Scalar dot = 0, yy = 0, zz = 0;
  for (int i = 0; i < d; ++i) {
    Scalar y = 0, z = 0;
    for (int j = 0; j <= i; ++j) {
      y += w[i * d + j] * (x[j] - mu[j]);
      z += w[i * d + j] * f[j];
    }
    dot += y * z;
    yy += y * y;
    zz += z * z;
  }
  *scale = std::sqrt(yy * zz);
  return dot;
}

}  // namespace detail

/// Condition (b) at a target-centred x of `region` (the pair G^lower, G^upper, or G^lower's own
/// dynamics at a start), where the dynamics give f; for a chain, Omega^(lower+1):
///   pairs with G^1 (Omega^1):  -x . f     (the flow approaches the target), scale |x| |f|;
///   a start (Omega^K):  v^K . f           (the flow runs along the motion), scale |f|;
///   between:  rate_upper - rate_lower, rate_j = (x - mu_x^j)^T (Sxx^j)^-1 f (the flow
///             approaches G^upper's centre faster than G^lower's), scale both rates' scales.
/// Sums run in index order, so every caller gets the same bits for the same input.
template <typename View>
ConditionB<typename View::Scalar> condition_b(const View& view, Subregion region,
                                              const typename View::Scalar* x,
                                              const typename View::Scalar* f) {
  using Scalar = typename View::Scalar;
  const int d = View::Dim == Eigen::Dynamic ? view.dim : View::Dim;
  ConditionB<Scalar> out;
  if (region.lower == 0) {
    Scalar dot = 0, xx = 0, ff = 0;
    for (int i = 0; i < d; ++i) {
      dot += x[i] * f[i];
      xx += x[i] * x[i];
      ff += f[i] * f[i];
    }
    out.value = -dot;
    out.scale = std::sqrt(xx) * std::sqrt(ff);
  } else if (region.upper < 0) {
    const Scalar* v = view.normal + region.lower * d;
    Scalar dot = 0, ff = 0;
    for (int i = 0; i < d; ++i) {
      dot += v[i] * f[i];
      ff += f[i] * f[i];
    }
    out.value = dot;
    out.scale = std::sqrt(ff);
  } else {
    Scalar scale_next = 0, scale_here = 0;
    const Scalar next = detail::mahalanobis_rate(view, region.upper, x, f, &scale_next);
    const Scalar here = detail::mahalanobis_rate(view, region.lower, x, f, &scale_here);
    out.value = next - here;
    out.scale = scale_next + scale_here;
  }
  return out;
}

/// Condition (b) on the field the view describes, at a target-centred x of D where the
/// evaluation `e` was made from the densities log_n, with the tolerance rule value > tolerance x
/// scale. kPaper: condition_b of e's subregion on e's velocity. kSmooth (EXTENSION,
/// docs/interpretation.md): f is a convex combination of subregions' dynamics
/// (detail::for_each_share), and (b) holds when f passes the (b) of Eq. 10's subregion at x
/// (e's) or else when every subregion taking part passes its own (b) on its own dynamics; the
/// result is then the worst of those (the lowest value / scale; a zero scale is the worst).
/// `from`, when given, receives the subregion the result came from.
template <typename View>
ConditionB<typename View::Scalar> field_condition_b(
    const View& view, const typename View::Scalar* x, const typename View::Scalar* log_n,
    const Evaluation<typename View::Scalar, View::Dim>& e, typename View::Scalar tolerance,
    Subregion* from = nullptr) {
  using Scalar = typename View::Scalar;
  const ConditionB<Scalar> blend = condition_b(view, subregion_of(e), x, e.velocity.data());
  if (from) *from = subregion_of(e);
  if (view.form != FieldForm::kSmooth || blend.value > tolerance * blend.scale) return blend;
  ConditionB<Scalar> worst;
  Subregion worst_region;
  Scalar worst_relative = 0;
  bool first = true;
  const int nearest = nearest_gaussian(log_n, view.num_gaussians);
  bmds::detail::for_each_share(view, x, log_n, nearest, [&](Subregion region, Scalar) {
    Scalar f[max_dim_of(View::Dim)];
    region_velocity(view, region, x, log_n, f);
    const ConditionB<Scalar> b = condition_b(view, region, x, f);
    const Scalar relative = b.scale > Scalar(0) ? b.value / b.scale : Scalar(-1);
    if (first || relative < worst_relative) {
      worst = b;
      worst_region = region;
      worst_relative = relative;
      first = false;
    }
  });
  if (!(worst.value > tolerance * worst.scale)) return blend;  // neither reading holds
  if (from) *from = worst_region;
  return worst;
}

}  // namespace bmds::model
