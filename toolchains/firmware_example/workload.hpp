// The firmware example's fixed workload, the same on every target: the field of Eq. 10
// evaluated on a fixed grid plus special states, and trajectories integrated from fixed starts.
// Every input is built from the model's own values plus small multiples of powers of two
// (exact in float and double), so every IEEE-754 target starts from the very same bits.
// Real-time safe: yes (no heap, no exceptions, no I/O).
#pragma once

#include "bmds/runtime/fingerprint.hpp"
#include "bmds/runtime/integrate.hpp"

namespace bmds_firmware {

/// Adds one evaluation to the hash: every velocity component's bits, the region, D membership
/// and the status (one-ulp differences must show: an integrated state could hide them).
template <typename Scalar, int Dim>
void hash_evaluation(bmds::Fnv1a64& hash, const bmds::Evaluation<Scalar, Dim>& e) noexcept {
  for (int i = 0; i < Dim; ++i) hash.add_bits(e.velocity[i]);
  hash.add_byte(static_cast<std::uint8_t>(e.region));
  hash.add_byte(e.in_domain ? 1 : 0);
  hash.add_byte(static_cast<std::uint8_t>(e.status));
}

/// Grid offsets per axis around the target: d = 2: n/16 for n = -16..16 (33 x 33 = 1089
/// states); larger d: {-3, -1, 1, 3}/8 (4^6 = 4096 states for d = 6).
template <int Dim>
struct GridShape {
  static constexpr int kPoints = Dim <= 2 ? 33 : 4;
};

template <typename Scalar, int Dim>
Scalar grid_offset(int n) noexcept {
  if (GridShape<Dim>::kPoints == 33) return static_cast<Scalar>(n - 16) / Scalar(16);
  return static_cast<Scalar>(2 * n - 3) / Scalar(8);
}

struct GridResult {
  std::uint64_t hash = 0;
  int states = 0;
  int failures = 0;  ///< evaluations of finite states that did not return kOk
};

/// Calls visit(state) for every fixed state: the grid around the target, every Gaussian's
/// mean, far away (outside D, at 2^20 scale), 2^-20 from the target, and exactly the target.
template <typename View, typename Visitor>
void for_each_grid_state(const View& model, Visitor&& visit) noexcept {
  using Scalar = typename View::Scalar;
  constexpr int d = View::Dim;
  constexpr int points = GridShape<d>::kPoints;
  bmds::StateVector<Scalar, d> xi;
  int total = 1;
  for (int i = 0; i < d; ++i) total *= points;
  for (int index = 0; index < total; ++index) {
    int rest = index;
    for (int i = 0; i < d; ++i) {
      xi[i] = model.target[i] + grid_offset<Scalar, d>(rest % points);
      rest /= points;
    }
    visit(xi);
  }
  for (int k = 0; k < model.num_gaussians; ++k) {
    for (int i = 0; i < d; ++i) xi[i] = model.target[i] + model.mu_x[k * d + i];
    visit(xi);
  }
  for (int sign = -1; sign <= 1; sign += 2) {
    for (int i = 0; i < d; ++i) xi[i] = static_cast<Scalar>(sign * (i + 1)) * Scalar(1048576);
    visit(xi);
    for (int i = 0; i < d; ++i) {
      xi[i] = model.target[i] + static_cast<Scalar>(sign * (i + 1)) * Scalar(0x1p-20);
    }
    visit(xi);
  }
  for (int i = 0; i < d; ++i) xi[i] = model.target[i];
  visit(xi);
}

/// The field of Eq. 10 at every fixed state (for_each_grid_state), hashed.
template <typename View>
GridResult evaluate_grid(const View& model) noexcept {
  bmds::Fnv1a64 hash;
  GridResult result;
  for_each_grid_state(model, [&](const bmds::StateVector<typename View::Scalar, View::Dim>& xi) {
    const auto e = bmds::evaluate(model, xi);
    hash_evaluation(hash, e);
    ++result.states;
    if (e.status != bmds::Status::kOk) ++result.failures;
  });
  result.hash = hash.value();
  return result;
}

template <typename Scalar, int Dim>
struct TrajectoryResult {
  std::uint64_t hash = 0;
  int steps = 0;
  int failures = 0;
  bmds::StateVector<Scalar, Dim> final_state;
};

/// Explicit Euler (integrate_step, Eq. 10) for `steps` periods of 2^-8 s from `start`, with the
/// speed limit max_speed_per_s (0 = none; > 0 exercises the limiter's sqrt). Every step's
/// velocity goes into the hash.
template <typename View>
TrajectoryResult<typename View::Scalar, View::Dim> integrate_trajectory(
    const View& model, const bmds::StateVector<typename View::Scalar, View::Dim>& start, int steps,
    typename View::Scalar max_speed_per_s) noexcept {
  using Scalar = typename View::Scalar;
  TrajectoryResult<Scalar, View::Dim> result;
  bmds::Fnv1a64 hash;
  auto xi = start;
  const Scalar dt_s = Scalar(0x1p-8);
  for (int n = 0; n < steps; ++n) {
    const auto step = bmds::integrate_step(model, xi, dt_s, max_speed_per_s);
    hash_evaluation(hash, step.evaluation);
    hash.add_byte(step.speed_limited ? 1 : 0);
    if (step.evaluation.status != bmds::Status::kOk) ++result.failures;
    xi = step.next;
  }
  result.hash = hash.value();
  result.steps = steps;
  result.final_state = xi;
  return result;
}

/// Start number `which` (0..2): at the start Gaussian G^K's mean, next to it, and far outside D.
template <typename View>
bmds::StateVector<typename View::Scalar, View::Dim> trajectory_start(const View& model,
                                                                     int which) noexcept {
  using Scalar = typename View::Scalar;
  constexpr int d = View::Dim;
  const int last = model.num_gaussians - 1;
  bmds::StateVector<Scalar, d> xi;
  for (int i = 0; i < d; ++i) {
    const Scalar mean = model.target[i] + model.mu_x[last * d + i];
    if (which == 0) xi[i] = mean;
    if (which == 1) xi[i] = mean + static_cast<Scalar>(i % 2 == 0 ? 1 : -1) * Scalar(0.125);
    if (which == 2) xi[i] = model.target[i] + static_cast<Scalar>(i + 2) * Scalar(0.75);
  }
  return xi;
}

}  // namespace bmds_firmware
