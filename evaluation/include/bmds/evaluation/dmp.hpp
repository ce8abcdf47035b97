// DMP baseline of Table I: one dynamic movement primitive per dimension (Ijspeert, Nakanishi &
// Schaal, ICRA 2002), a critically damped spring towards the goal g driven by a learned
// forcing term that a decaying phase switches off:
//   tau z' = alpha_z (beta_z (g - y) - z) + f(s),   tau y' = z,   tau s' = -alpha_s s,
//   f(s) = (sum_i psi_i(s) w_i / sum_i psi_i(s)) s (g - y0),   psi_i = exp(-h_i (s - c_i)^2).
// The weights come from locally weighted regression (one weighted least-squares fit per basis
// function) on all demos pooled. The phase form of the canonical system is the later standard
// (Ijspeert et al. 2013); the 2002 paper drives f by a second-order canonical system.
#pragma once

#include "bmds/evaluation/motion_model.hpp"

namespace bmds::evaluation {

struct DmpOptions {
  int num_basis = 20;  ///< basis functions per dimension (the benchmark: LWPR's RF count)
  double alpha_z = 25.0;
  double beta_z = 6.25;  ///< alpha_z / 4: critically damped
  double alpha_s = 4.0;  ///< phase at the demo's end: exp(-alpha_s)
};

class Dmp final : public MotionModel {
 public:
  /// Learns from the demos (positions, velocities, time); the goal is `target`, tau the mean
  /// demo duration.
  Dmp(const trainer::Demonstrations& demos, const Eigen::VectorXd& target,
      const DmpOptions& options);
  std::string name() const override { return "DMP"; }
  int dim() const override { return static_cast<int>(goal_.size()); }
  /// Basis weights of every dimension, plus the goal and tau.
  int num_parameters() const override;
  int size() const override { return options_.num_basis; }
  bool is_autonomous() const override { return false; }
  /// A DMP is not a function of position alone: throws std::logic_error.
  Eigen::VectorXd velocity(const Eigen::VectorXd& xi) const override;
  /// Integrates y, z and s with explicit Euler from rest at `start`.
  Trajectory rollout(const Eigen::VectorXd& start, const RolloutOptions& options) const override;
  /// Open-loop reproduction from the demo's start; its velocities at the demo's time stamps.
  Eigen::MatrixXd predict_along(const trainer::Demonstration& demo) const override;
  /// The forcing term of dimension i at phase s, for a movement from y0 (tests).
  double forcing(int i, double s, double y0) const;
  double tau_s() const { return tau_s_; }

 private:
  DmpOptions options_;
  Eigen::VectorXd goal_;
  double tau_s_ = 1.0;
  Eigen::VectorXd centres_, widths_;  ///< c_i, h_i
  Eigen::MatrixXd weights_;           ///< d x N
};

}  // namespace bmds::evaluation
