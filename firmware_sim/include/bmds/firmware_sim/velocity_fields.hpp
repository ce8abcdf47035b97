// Velocity fields the joint controller can follow: anything callable as
//   bool field(const double* q_rad, double* q_dot_rad_s) noexcept   (false: no valid output)
// The BM model (runtime/evaluate.hpp, Eq. 10) through ModelViewField, and an analytic linear
// attractor for tests that must not depend on a trained model.
#pragma once

#include "bmds/runtime/evaluate.hpp"

namespace bmds::fw {

/// xi_dot = -gain (xi - target): globally stable, used as a stand-in for a trained model.
template <int N>
struct LinearAttractorField {
  double target_rad[N] = {};
  double gain_per_s = 1.0;
  /// Real-time safe: yes.
  bool operator()(const double* q, double* q_dot) const noexcept {
    for (int i = 0; i < N; ++i) q_dot[i] = -gain_per_s * (q[i] - target_rad[i]);
    return true;
  }
};

/// A BM model (trainer view or generated constexpr view) in joint space: Eq. 10 via
/// bmds::evaluate. The view must outlive the field.
template <typename View>
struct ModelViewField {
  const View* view = nullptr;
  /// Real-time safe: yes.
  bool operator()(const double* q, double* q_dot) const noexcept {
    using Scalar = typename View::Scalar;
    const int d = View::Dim == Eigen::Dynamic ? view->dim : View::Dim;
    StateVector<Scalar, View::Dim> xi;
    xi.resize(d);
    for (int i = 0; i < d; ++i) xi[i] = static_cast<Scalar>(q[i]);
    const auto result = evaluate(*view, xi);
    if (result.status != Status::kOk) return false;
    for (int i = 0; i < d; ++i) q_dot[i] = static_cast<double>(result.velocity[i]);
    return true;
  }
};

}  // namespace bmds::fw
