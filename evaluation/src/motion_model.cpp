#include "bmds/evaluation/motion_model.hpp"

#include <cmath>
#include <stdexcept>

namespace bmds::evaluation {

// Explicit Euler with a fixed step: the integrator a controller running f at a fixed rate
// realizes, so convergence here is convergence of the deployed loop at that rate.
Trajectory MotionModel::rollout(const Eigen::VectorXd& start, const RolloutOptions& options) const {
  if (start.size() != dim() || options.target.size() != dim()) {
    throw std::invalid_argument(name() + ": roll-out start/target dimension mismatch");
  }
  if (!(options.dt_s > 0.0) || options.record_every < 1) {
    throw std::invalid_argument("roll-out: dt_s must be positive, record_every >= 1");
  }
  const long max_steps = static_cast<long>(std::ceil(options.time_limit_s / options.dt_s));
  const int d = dim();
  std::vector<Eigen::VectorXd> kept;
  Eigen::VectorXd x = start;
  Eigen::VectorXd v = velocity(x);
  Trajectory out;
  out.end = RolloutEnd::kTimeLimit;
  long step = 0;
  long entered = -1;  // step at which the state entered the tolerance ball (settling)
  kept.push_back(x);
  for (;;) {
    const double dist = (x - options.target).norm();
    if (!std::isfinite(dist) || !v.allFinite()) {
      out.end = RolloutEnd::kNonFinite;
      break;
    }
    if (dist <= options.tolerance) {
      if (entered < 0) entered = step;
      if (step - entered >= options.settle_steps) {
        out.end = RolloutEnd::kConverged;
        break;
      }
    } else {
      entered = -1;
    }
    if (dist > options.divergence_radius) {
      out.end = RolloutEnd::kDiverged;
      break;
    }
    if (entered < 0 && v.norm() < options.stall_speed) {
      out.end = RolloutEnd::kStalled;
      break;
    }
    if (step >= max_steps) break;
    x += options.dt_s * v;
    ++step;
    v = velocity(x);
    if (step % options.record_every == 0) kept.push_back(x);
  }
  if (step % options.record_every != 0) kept.push_back(x);
  out.pos.resize(d, static_cast<Eigen::Index>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) out.pos.col(static_cast<Eigen::Index>(i)) = kept[i];
  out.dt_s = options.dt_s * options.record_every;
  out.duration_s =
      static_cast<double>(out.end == RolloutEnd::kConverged ? entered : step) * options.dt_s;
  out.final_state = x;
  out.final_velocity = v;
  return out;
}

Eigen::MatrixXd MotionModel::predict_along(const trainer::Demonstration& demo) const {
  Eigen::MatrixXd out(demo.pos.rows(), demo.pos.cols());
  for (Eigen::Index t = 0; t < demo.pos.cols(); ++t) out.col(t) = velocity(demo.pos.col(t));
  return out;
}

}  // namespace bmds::evaluation
