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
  step.evaluation = evaluate(model, xi);
  step.next = xi;
  if (step.evaluation.status != Status::kOk) return step;
  if (!detail::is_finite(dt_s) || dt_s < Scalar(0) || max_speed_per_s != max_speed_per_s) {
    step.evaluation.status = Status::kNonFiniteState;
    step.evaluation.velocity.setZero();
    return step;
  }
  if (max_speed_per_s > Scalar(0)) {
    step.speed_limited = detail::limit_speed(step.evaluation.velocity, max_speed_per_s);
  }
  const int d = static_cast<int>(xi.size());
  for (int i = 0; i < d; ++i) {
    step.next[i] = xi[i] + dt_s * step.evaluation.velocity[i];
    if (!detail::is_finite(step.next[i])) {
      step.next = xi;
      step.evaluation.velocity.setZero();
      step.evaluation.status = Status::kNonFiniteResult;
      step.speed_limited = false;
      return step;
    }
  }
  return step;
}

}  // namespace bmds
