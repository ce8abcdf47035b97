// The bundled example's 2-D spirals (seed 1, 4 demos) lifted to 3-D, for trainer tests in d > 2.
#pragma once

#include <Eigen/Core>

#include "bmds/trainer/demonstration.hpp"
#include "bmds/trainer/example_demonstrations.hpp"

namespace bmds::test {

/// Each demo gains a third coordinate z(xy, u, start): xy its 2-D sample, u in [0, 1] its
/// normalized time from the start (0) to the target (1), start the demo's first 2-D sample.
/// Velocities are left to forward differences.
template <typename Z>
trainer::Demonstrations lifted_example(Z z) {
  trainer::Demonstrations demos = trainer::make_example_demonstrations(1, 4);
  for (trainer::Demonstration& d : demos) {
    Eigen::MatrixXd pos(3, d.pos.cols());
    pos.topRows(2) = d.pos;
    const double last = static_cast<double>(d.pos.cols() - 1);
    for (Eigen::Index s = 0; s < d.pos.cols(); ++s)
      pos(2, s) = z(Eigen::Vector2d(d.pos.col(s)), static_cast<double>(s) / last,
                    Eigen::Vector2d(d.pos.col(0)));
    d.pos = pos;
    d.vel.resize(0, 0);
  }
  return demos;
}

}  // namespace bmds::test
