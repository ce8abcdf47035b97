// The one interface every learned motion model of the benchmark implements (BM, GMR-EM, LWPR,
// DMP), so that all of them share the roll-out, the metrics, the verifier and the plots: a row
// of a table is one model type, never a different evaluation path.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "bmds/trainer/demonstration.hpp"

namespace bmds::evaluation {

/// How a roll-out is integrated (explicit Euler, fixed step) and when it stops.
struct RolloutOptions {
  Eigen::VectorXd target;           ///< the attractor the motion should reach
  double dt_s = 0.01;               ///< Euler step [s]
  double time_limit_s = 10.0;       ///< stop (not converged) after this much simulated time
  double tolerance = 1e-3;          ///< converged when |xi - target| <= tolerance
  double divergence_radius = 1e12;  ///< stop (diverged) when |xi - target| exceeds this
  /// Converged only once the state stayed in the tolerance ball for this many further steps
  /// (the end time is the entry time); 0: at the first entry.
  int settle_steps = 0;
  int record_every = 1;  ///< keep every n-th state in Trajectory::pos (1 = all)
  /// Stop (stalled) when |f| falls below this away from the target: an equilibrium that is
  /// not the target, e.g. LWPR's zero output far from all receptive fields. 0: never.
  double stall_speed = 0.0;
};

/// Why a roll-out ended.
enum class RolloutEnd { kConverged, kTimeLimit, kDiverged, kNonFinite, kStalled };

struct Trajectory {
  Eigen::MatrixXd pos;  ///< d x N recorded states, pos.col(0) = start, last = final
  double dt_s = 0.0;    ///< time between recorded columns
  RolloutEnd end = RolloutEnd::kTimeLimit;
  double duration_s = 0.0;         ///< simulated time until the end
  Eigen::VectorXd final_state;     ///< the state at the end (also the last column of pos)
  Eigen::VectorXd final_velocity;  ///< f at the final state
};

/// The one termination rule and recording of every roll-out (the Euler integration of f below
/// and the DMP's own integration). Before each step ends() is given the state and its velocity;
/// after the step stepped() records the new state; finish() returns the trajectory.
class RolloutTracker {
 public:
  /// `autonomous`: the model is a dynamical system of position alone (stalling applies).
  RolloutTracker(const Eigen::VectorXd& start, const RolloutOptions& options, bool autonomous);

  /// Whether the roll-out ends at state x with velocity v, checked in this order: a non-finite
  /// distance or velocity (kNonFinite); within `tolerance` of the target for `settle_steps`
  /// further steps (kConverged; the end time is the entry); farther than `divergence_radius`
  /// (kDiverged); outside the tolerance ball and slower than `stall_speed` (kStalled, for an
  /// autonomous model only: a DMP starts at rest by construction); `time_limit_s` reached.
  bool ends(const Eigen::VectorXd& x, const Eigen::VectorXd& v);
  /// Records the state after one more step.
  void stepped(const Eigen::VectorXd& x);
  /// The trajectory that ended at x with velocity v.
  Trajectory finish(const Eigen::VectorXd& x, const Eigen::VectorXd& v);

 private:
  const RolloutOptions& options_;
  bool autonomous_;
  long max_steps_ = 0;
  long step_ = 0;
  long entered_ = -1;  ///< step at which the state entered the tolerance ball (settling)
  RolloutEnd end_ = RolloutEnd::kTimeLimit;
  std::vector<Eigen::VectorXd> kept_;
};

/// A learned motion model. velocity() is the dynamical system xi_dot = f(xi); models whose
/// state is more than the position (DMP: phase and velocity) are not autonomous and override
/// rollout() and predict_along() instead.
class MotionModel {
 public:
  virtual ~MotionModel() = default;
  virtual std::string name() const = 0;
  virtual int dim() const = 0;
  /// Number of learned scalar parameters (docs/metrics.md says what each model counts).
  virtual int num_parameters() const = 0;
  /// Model size as the paper reports it: K Gaussians, LWPR receptive fields, DMP basis functions.
  virtual int size() const = 0;
  /// True when the model is a position-only dynamical system (velocity() is defined).
  virtual bool is_autonomous() const { return true; }
  /// xi_dot = f(xi). Throws std::logic_error for non-autonomous models.
  virtual Eigen::VectorXd velocity(const Eigen::VectorXd& xi) const = 0;
  /// Roll-out from `start`; the default integrates velocity() with explicit Euler.
  virtual Trajectory rollout(const Eigen::VectorXd& start, const RolloutOptions& options) const;
  /// The model's velocities at the demonstration's samples (d x S), the input of e_bar (Eq. 3):
  /// f(pos_t) for a dynamical system; a DMP reproduces the demo open-loop from its start and
  /// reports its velocity at the demo's time stamps.
  virtual Eigen::MatrixXd predict_along(const trainer::Demonstration& demo) const;
};

}  // namespace bmds::evaluation
