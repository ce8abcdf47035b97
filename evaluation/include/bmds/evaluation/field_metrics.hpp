// What a robot feels of a learned field, beyond accuracy on the demonstrations: how fast it is
// commanded to move anywhere near the task, whether the command jumps between neighbouring
// states, and how hard it accelerates along its own roll-outs. All relative to the
// demonstrations (their peak speed, their largest acceleration), so that methods and shapes
// compare. docs/metrics.md gives the definitions.
#pragma once

#include <cstdint>
#include <limits>

#include "bmds/evaluation/motion_model.hpp"
#include "bmds/evaluation/verifier.hpp"

namespace bmds::evaluation {

struct FieldMetricsOptions {
  Box box;  ///< where the field is probed (the benchmark: the demos' box x3)
  Eigen::VectorXd target;
  double length = 0.0;           ///< L, the demos' box diagonal; the continuity step is 1e-4 L
  double peak_speed = 0;         ///< the demos' largest speed
  double peak_acceleration = 0;  ///< the demos' largest acceleration (finite differences)
  int grid = 200;                ///< speed probes per axis (d = 2); d != 2: grid^2 random points
  int lines = 64;                ///< continuity: lines per axis (d = 2), or random lines (d != 2)
  double dt_s = 0.01;            ///< roll-outs: explicit Euler step (the demos' sample period)
  double time_limit_s = 30.0;
  int rollout_grid = 16;  ///< roll-out starts per axis over `box` (d = 2); d != 2: grid^2 random
  std::uint64_t seed = 1;
};

/// NaN: not measured (a model that is not a field of position: no probes over the box).
struct FieldMetrics {
  double max_speed = std::numeric_limits<double>::quiet_NaN();  ///< max |f| over the box / peak
  double max_jump = std::numeric_limits<double>::quiet_NaN();   ///< max |f(x')-f(x)|, 1e-4 L / peak
  double max_rollout_speed = 0.0;  ///< max speed along the roll-outs / peak demo speed
  double max_acceleration = 0.0;   ///< max |v_{t+1} - v_t| / dt along roll-outs / demos' max
  Eigen::VectorXd max_speed_at;    ///< where each maximum was found
  Eigen::VectorXd max_jump_at;
  int probes = 0, steps = 0, rollouts = 0;  ///< evaluations behind each figure
};

/// The demos' largest speed and acceleration (|v_{t+1} - v_t| / dt between samples).
void demo_peaks(const trainer::Demonstrations& demos, double& peak_speed,
                double& peak_acceleration);

/// Probes a model (speed and continuity over the box for autonomous models only); `extra_starts`
/// (e.g. the demos' starts) join the roll-outs.
FieldMetrics measure_field(const MotionModel& model, const FieldMetricsOptions& options,
                           const std::vector<Eigen::VectorXd>& extra_starts = {});

/// What a robot feels, as `bmds benchmark` and `bmds verify` report it: measure_field over the
/// demos' box x3 (10^4 speed probes, 16 continuity lines, an 8 x 8 grid of roll-outs and the
/// demos' starts), relative to the demos' peaks. `box` is the demos' own box; the demos need
/// velocities and time stamps.
FieldMetrics measure_robot_feel(const MotionModel& model, const trainer::Demonstrations& demos,
                                const Box& box, const Eigen::VectorXd& target);

}  // namespace bmds::evaluation
