// DMP baseline of Table I: one dynamic movement primitive per dimension in the formulation of
// Ijspeert, Nakanishi & Schaal, "Learning attractor landscapes for learning motor primitives"
// (NIPS 15, 2002), which the ICRA 2010 paper compares with. Per dimension a critically damped
// spring to the goal g, whose velocity equation carries the learned forcing term, driven by a
// second-order canonical system (not the later first-order phase of Ijspeert et al. 2013):
//   transformation:  tau z' = alpha_z (beta_z (g - y) - z),   tau y' = z + f
//   canonical:       tau v' = alpha_v (beta_v (g - x) - v),   tau x' = v
//   forcing term:    f = sum_i psi_i w_i v / sum_i psi_i,    psi_i = exp(-h_i (x~ - c_i)^2),
//                    x~ = (x - x0) / (g - x0)
// We integrate the canonical system in its normalized coordinates x~ (0 -> 1) and v~ =
// v / (g - x0); with x0 = y0 this is the same system, f = sum psi w v~ / sum psi * (g - y0),
// and one canonical state serves all dimensions. The weights come from locally weighted
// regression (one weighted least-squares fit per basis function) of f_target = tau y'_demo - z,
// z integrated along the demonstration, on all demos pooled.
#pragma once

#include "bmds/evaluation/motion_model.hpp"

namespace bmds::evaluation {

struct DmpOptions {
  int num_basis = 20;  ///< basis functions per dimension (the benchmark: LWPR's RF count)
  double alpha = 8.0;  ///< alpha_z = alpha_v; beta_z = beta_v = alpha / 4 (critically damped)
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
  /// Integrates y, z and the canonical x~, v~ with explicit Euler from rest at `start`.
  Trajectory rollout(const Eigen::VectorXd& start, const RolloutOptions& options) const override;
  /// Open-loop reproduction from the demo's start; its velocities at the demo's time stamps.
  Eigen::MatrixXd predict_along(const trainer::Demonstration& demo) const override;
  /// The forcing term f of dimension i at the canonical state (x~, v~), for a movement from y0.
  double forcing(int i, double x_norm, double v_norm, double y0) const;
  double tau_s() const { return tau_s_; }

 private:
  /// The state of one DMP run (all dimensions) and its Euler step of length h [s], given
  /// y' = velocity_of(s, y0) there.
  struct State {
    Eigen::VectorXd y, z;
    double x = 0.0, v = 0.0;  ///< canonical x~, v~
  };
  Eigen::VectorXd velocity_of(const State& s, const Eigen::VectorXd& y0) const;
  void step(State& s, const Eigen::VectorXd& ydot, double h) const;

  DmpOptions options_;
  Eigen::VectorXd goal_;
  double tau_s_ = 1.0;
  Eigen::VectorXd centres_, widths_;  ///< c_i, h_i
  Eigen::MatrixXd weights_;           ///< d x N
};

}  // namespace bmds::evaluation
