#include "bmds/evaluation/motion_model.hpp"

#include <cmath>
#include <stdexcept>

namespace bmds::evaluation {

RolloutTracker::RolloutTracker(const Eigen::VectorXd& start, const RolloutOptions& options,
                               bool autonomous)
    : options_(options), autonomous_(autonomous), kept_{start} {
  if (!(options.dt_s > 0.0) || options.record_every < 1) {
    throw std::invalid_argument("roll-out: dt_s must be positive, record_every >= 1");
  }
  max_steps_ = static_cast<long>(std::ceil(options.time_limit_s / options.dt_s));
}

bool RolloutTracker::ends(const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
  const double dist = (x - options_.target).norm();
  if (!std::isfinite(dist) || !v.allFinite()) {
    end_ = RolloutEnd::kNonFinite;
    return true;
  }
  if (dist <= options_.tolerance) {
    if (entered_ < 0) entered_ = step_;
    if (step_ - entered_ >= options_.settle_steps) {
      end_ = RolloutEnd::kConverged;
      return true;
    }
  } else {
    entered_ = -1;
  }
  if (dist > options_.divergence_radius) {
    end_ = RolloutEnd::kDiverged;
    return true;
  }
  if (autonomous_ && entered_ < 0 && v.norm() < options_.stall_speed) {
    end_ = RolloutEnd::kStalled;
    return true;
  }
  return step_ >= max_steps_;
}

void RolloutTracker::stepped(const Eigen::VectorXd& x) {
  ++step_;
  if (step_ % options_.record_every == 0) kept_.push_back(x);
}

Trajectory RolloutTracker::finish(const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
  if (step_ % options_.record_every != 0) kept_.push_back(x);
  Trajectory out;
  out.end = end_;
  out.pos.resize(x.size(), static_cast<Eigen::Index>(kept_.size()));
  for (size_t i = 0; i < kept_.size(); ++i) out.pos.col(static_cast<Eigen::Index>(i)) = kept_[i];
  out.dt_s = options_.dt_s * options_.record_every;
  out.duration_s =
      static_cast<double>(end_ == RolloutEnd::kConverged ? entered_ : step_) * options_.dt_s;
  out.final_state = x;
  out.final_velocity = v;
  return out;
}

// Explicit Euler with a fixed step: the integrator a controller running f at a fixed rate
// realizes, so convergence here is convergence of the deployed loop at that rate.
Trajectory MotionModel::rollout(const Eigen::VectorXd& start, const RolloutOptions& options) const {
  if (start.size() != dim() || options.target.size() != dim()) {
    throw std::invalid_argument(name() + ": roll-out start/target dimension mismatch");
  }
  RolloutTracker tracker(start, options, true);
  Eigen::VectorXd x = start;
  Eigen::VectorXd v = velocity(x);
  while (!tracker.ends(x, v)) {
    x += options.dt_s * v;
    v = velocity(x);
    tracker.stepped(x);
  }
  return tracker.finish(x, v);
}

Eigen::MatrixXd MotionModel::predict_along(const trainer::Demonstration& demo) const {
  Eigen::MatrixXd out(demo.pos.rows(), demo.pos.cols());
  for (Eigen::Index t = 0; t < demo.pos.cols(); ++t) out.col(t) = velocity(demo.pos.col(t));
  return out;
}

}  // namespace bmds::evaluation
