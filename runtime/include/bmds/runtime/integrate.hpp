// One closed-loop integration step of xi_dot = f(xi) (Eq. 10): the position setpoint for the
// next control period from the current state. Header-only, C++17, no heap, no exceptions.
//
// Explicit Euler, xi_next = xi + dt f(xi): the setpoint a position-controlled joint should reach
// one period ahead. Closed loop (the state is measured anew every period) keeps Euler's error
// from accumulating; for open-loop rollouts the step must stay below 2 / max|eig(A^1)|, the
// bound the trainer reports, so that the fallback A^1 xi remains stable when discretized.
#pragma once

#include <cmath>
#include <limits>

#include "bmds/runtime/evaluate.hpp"

namespace bmds {

/// The next state and the evaluation it came from.
template <typename Scalar, int Dim>
struct IntegrationStep {
  StateVector<Scalar, Dim> next;       ///< xi + dt_s * velocity (xi itself when status != kOk)
  Evaluation<Scalar, Dim> evaluation;  ///< f(xi); its velocity is the one applied (limited)
  bool speed_limited = false;          ///< the velocity was scaled down to max_speed_per_s
};

namespace detail {

/// Scales v in place so that |v| <= max_speed (up to rounding: a few ulps); true when it had
/// to. Overflow-safe for any finite v (the norm is taken of v / max|v_i|).
template <typename Scalar, int Dim>
inline bool limit_speed(StateVector<Scalar, Dim>& v, Scalar max_speed) noexcept {
  const int d = static_cast<int>(v.size());
  Scalar largest = 0;
  for (int i = 0; i < d; ++i) {
    const Scalar magnitude = v[i] < Scalar(0) ? -v[i] : v[i];
    if (magnitude > largest) largest = magnitude;
  }
  if (largest <= Scalar(0)) return false;
  Scalar sum = 0;
  for (int i = 0; i < d; ++i) {
    const Scalar u = v[i] / largest;
    sum += u * u;
  }
  const Scalar root = std::sqrt(sum);  // sqrt is correctly rounded on IEEE targets
  const Scalar norm = largest * root;
  if (!(norm > max_speed)) return false;
  const Scalar scale = max_speed / norm;
  if (is_finite(norm) && scale >= std::numeric_limits<Scalar>::min()) {
    for (int i = 0; i < d; ++i) v[i] *= scale;
    return true;
  }
  // |v| beyond the largest finite value, or a scale so small that it would lose bits as a
  // subnormal: scale the normalized v / max|v_i| instead.
  const Scalar unit_scale = max_speed / root;
  for (int i = 0; i < d; ++i) v[i] = (v[i] / largest) * unit_scale;
  return true;
}

}  // namespace detail

/// Per-axis velocity limits, for joint-space models: |f_i| <= max_rate_per_s[i] on every axis
/// with a positive limit (state units per second; <= 0: that axis is not limited).
template <typename Scalar, int Dim>
struct AxisRateLimits {
  Scalar max_rate_per_s[max_dim_of(Dim)] = {};
};

namespace detail {

/// Scales v as a whole (its direction kept) so that |v_i| <= limit_i on every limited axis:
/// by the smallest limit_i / |v_i| below 1, found in axis order. True when it had to.
template <typename Scalar, int Dim>
inline bool limit_axis_rates(StateVector<Scalar, Dim>& v,
                             const AxisRateLimits<Scalar, Dim>& limits) noexcept {
  const int d = static_cast<int>(v.size());
  Scalar scale = 1;
  for (int i = 0; i < d; ++i) {
    const Scalar limit = limits.max_rate_per_s[i];
    const Scalar magnitude = v[i] < Scalar(0) ? -v[i] : v[i];
    if (limit > Scalar(0) && magnitude * scale > limit) scale = limit / magnitude;
  }
  if (!(scale < Scalar(1))) return false;
  for (int i = 0; i < d; ++i) v[i] *= scale;
  return true;
}

/// A step that must not move: the status, a zero velocity, not limited (next is left to the
/// caller: xi).
template <typename Scalar, int Dim>
inline IntegrationStep<Scalar, Dim>& refuse(IntegrationStep<Scalar, Dim>& step,
                                            Status status) noexcept {
  step.evaluation.status = status;
  step.evaluation.velocity.setZero();
  step.speed_limited = false;
  return step;
}

/// The evaluation of f(xi) and the checks shared by every integrate_step: false (with the step
/// holding its status, a zero velocity and next = xi) when nothing may be integrated.
template <typename View>
inline bool evaluate_for_step(const View& model,
                              const StateVector<typename View::Scalar, View::Dim>& xi,
                              typename View::Scalar dt_s,
                              IntegrationStep<typename View::Scalar, View::Dim>& step) noexcept {
  using Scalar = typename View::Scalar;
  step.evaluation = evaluate(model, xi);
  step.next = xi;
  if (step.evaluation.status != Status::kOk) return false;
  if (!is_finite(dt_s) || dt_s < Scalar(0)) {
    refuse(step, Status::kNonFiniteState);
    return false;
  }
  return true;
}

/// next = xi + dt_s * velocity (explicit Euler), component by component; a component that
/// overflows refuses the step with kNonFiniteResult.
template <typename Scalar, int Dim>
inline void euler(const StateVector<Scalar, Dim>& xi, Scalar dt_s,
                  IntegrationStep<Scalar, Dim>& step) noexcept {
  const int d = static_cast<int>(xi.size());
  for (int i = 0; i < d; ++i) {
    step.next[i] = xi[i] + dt_s * step.evaluation.velocity[i];
    if (!is_finite(step.next[i])) {
      step.next = xi;
      refuse(step, Status::kNonFiniteResult);
      return;
    }
  }
}

}  // namespace detail

/// xi_next = xi + dt_s f(xi) with f of Eq. 10 (explicit Euler), the velocity first limited to
/// |f| <= max_speed_per_s (state units per second) when max_speed_per_s > 0; pass 0 for no
/// limit. A non-finite state, a non-finite/negative dt_s or a NaN max_speed_per_s gives status
/// kNonFiniteState; a next state that overflows gives kNonFiniteResult; both with a zero
/// velocity and next = xi. Real-time safe: yes.
template <typename View>
inline IntegrationStep<typename View::Scalar, View::Dim> integrate_step(
    const View& model, const StateVector<typename View::Scalar, View::Dim>& xi,
    typename View::Scalar dt_s, typename View::Scalar max_speed_per_s = 0) noexcept {
  using Scalar = typename View::Scalar;
  IntegrationStep<Scalar, View::Dim> step;
  if (!detail::evaluate_for_step(model, xi, dt_s, step)) return step;
  if (max_speed_per_s != max_speed_per_s) return detail::refuse(step, Status::kNonFiniteState);
  if (max_speed_per_s > Scalar(0)) {
    step.speed_limited = detail::limit_speed(step.evaluation.velocity, max_speed_per_s);
  }
  detail::euler(xi, dt_s, step);
  return step;
}

/// The same step with per-axis limits (a joint-space controller's joint velocity limits): f is
/// scaled as a whole, keeping its direction, until every limited axis is within its limit
/// (speed_limited says it was). Same statuses as above (a NaN limit: kNonFiniteState).
/// Real-time safe: yes.
template <typename View>
inline IntegrationStep<typename View::Scalar, View::Dim> integrate_step(
    const View& model, const StateVector<typename View::Scalar, View::Dim>& xi,
    typename View::Scalar dt_s,
    const AxisRateLimits<typename View::Scalar, View::Dim>& limits) noexcept {
  IntegrationStep<typename View::Scalar, View::Dim> step;
  if (!detail::evaluate_for_step(model, xi, dt_s, step)) return step;
  for (int i = 0; i < static_cast<int>(xi.size()); ++i) {
    if (limits.max_rate_per_s[i] != limits.max_rate_per_s[i]) {
      return detail::refuse(step, Status::kNonFiniteState);
    }
  }
  step.speed_limited = detail::limit_axis_rates(step.evaluation.velocity, limits);
  detail::euler(xi, dt_s, step);
  return step;
}

}  // namespace bmds
