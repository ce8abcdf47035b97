// Seeded test states for a model: near each Gaussian, along the chain, in the enlarged box, far
// away (up to 1e150 in double), exactly at and next to the target. mt19937_64 only (its output
// is specified by the standard), converted by hand, so every platform draws the same states.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "bmds/model/model_file.hpp"

namespace bmds::test {

/// Uniform in [0, 1) from the top 53 bits.
inline double unit_uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1p-53;
}

/// Approximately standard normal (sum of 12 uniforms - 6): portable, enough for test states.
inline double rough_normal(std::mt19937_64& rng) {
  double sum = 0;
  for (int i = 0; i < 12; ++i) sum += unit_uniform(rng);
  return sum - 6.0;
}

/// `count` states in the original coordinates. `max_magnitude` bounds the far-away states
/// (1e150 for double, 1e30 for float).
inline std::vector<Eigen::VectorXd> sample_states(const model::ModelFile& model, int count,
                                                  std::uint64_t seed, double max_magnitude) {
  std::mt19937_64 rng(seed);
  const int d = model.dim;
  const int num_k = static_cast<int>(model.gaussians.size());
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(d, HUGE_VAL), hi = -lo;
  for (const auto& g : model.gaussians) {
    lo = lo.cwiseMin(g.mu.head(d));
    hi = hi.cwiseMax(g.mu.head(d));
  }
  const Eigen::VectorXd centre = 0.5 * (lo + hi);
  const Eigen::VectorXd half = 0.75 * (hi - lo) + Eigen::VectorXd::Constant(d, 0.1);
  std::vector<Eigen::VectorXd> states;
  states.reserve(static_cast<std::size_t>(count));
  states.push_back(model.target);  // exactly at the target
  while (static_cast<int>(states.size()) < count) {
    const double kind = unit_uniform(rng);
    Eigen::VectorXd x(d);
    if (kind < 0.45) {  // near a Gaussian, up to ~3 standard deviations
      const auto& g = model.gaussians[static_cast<std::size_t>(rng() % num_k)];
      const Eigen::MatrixXd l = Eigen::LLT<Eigen::MatrixXd>(g.sigma.topLeftCorner(d, d)).matrixL();
      Eigen::VectorXd z(d);
      for (int i = 0; i < d; ++i) z[i] = rough_normal(rng) * 1.2;
      x = g.mu.head(d) + l * z;
    } else if (kind < 0.75) {  // between consecutive means
      const int k = static_cast<int>(rng() % (num_k > 1 ? num_k - 1 : 1));
      const double t = unit_uniform(rng);
      const auto& a = model.gaussians[static_cast<std::size_t>(k)].mu;
      const auto& b = model.gaussians[static_cast<std::size_t>(std::min(k + 1, num_k - 1))].mu;
      x = (1 - t) * a.head(d) + t * b.head(d);
      for (int i = 0; i < d; ++i) x[i] += 0.03 * rough_normal(rng);
    } else if (kind < 0.95) {  // the box around the means, enlarged
      for (int i = 0; i < d; ++i) x[i] = centre[i] + half[i] * (2 * unit_uniform(rng) - 1);
    } else if (kind < 0.98) {  // far away: magnitudes 1 .. max_magnitude
      const double exponent = unit_uniform(rng) * std::log10(max_magnitude);
      for (int i = 0; i < d; ++i) x[i] = (2 * unit_uniform(rng) - 1) * std::pow(10.0, exponent);
    } else {  // a hair off the target
      for (int i = 0; i < d; ++i)
        x[i] = std::ldexp(2 * unit_uniform(rng) - 1, -20 - static_cast<int>(rng() % 900));
    }
    states.push_back(x + model.target);
  }
  return states;
}

}  // namespace bmds::test
