// Every parameter of BM training, with the defaults of docs/interpretation.md.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace bmds::trainer {

struct TrainParameters {
  // Preprocessing and alignment (Section V).
  int num_samples = 50;               ///< T, aligned samples per demonstration
  double start_speed_fraction = 0.1;  ///< leading samples slower than this x peak speed are dropped
  double end_fraction = 0.02;         ///< G^1 covers this last fraction of the motion
  double start_fraction = 0.03;       ///< G^K covers this first fraction
  double pattern_similarity = 0.2;    ///< demos whose mean velocity cosine is below this (single
                                      ///< linkage) are different patterns: one chain each, from
                                      ///< G^1 (-1: every demo on one chain, as in the paper)
  // Regularization of Eq. 13: Sxx += (rho_x L)^2 I, Svv += (rho_v v_max)^2 I.
  double rho_x = 0.02;      ///< when the Gaussian has more samples than dimensions
  double rho_x_few = 0.03;  ///< when it has at most d samples (Sxx is rank deficient)
  double rho_v = 0.01;
  double ridge = 0.01;   ///< A^1 ridge: rho = ridge * tr(sum xi xi^T) / d
  double a1_clip = 0.1;  ///< sym(A^1) eigenvalues <= -a1_clip * max|eig(A^1)|
  // Accuracy (Eq. 3 / 12).
  double r = 0.6;
  double q = 0.4;
  double eps = 1e-4;
  std::optional<double> e_max;      ///< absolute gate; default max(0.2, 1.15 x initial e_bar)
  bool literal_error_gate = false;  ///< gate on the literal sqrt-of-mean form instead
  // Domain D (Eq. 10): delta = alpha * min of p over the training points.
  double alpha = 0.5;
  // Stability checks (Theorem 1), sampled.
  int grid_per_side = 120;   ///< 2-D mesh
  int check_points = 10000;  ///< d > 2 check set
  int plane_points = 300;    ///< per hyperplane
  int edge_points = 2000;    ///< on the edge of D
  int validation_points = 50000;
  /// Times a refuted certificate is repaired: the validation's new (b) failures join the check
  /// sets, training runs again and is validated on fresh points (0: the model is written as is).
  int validation_rounds = 3;
  /// (b) is required where p >= b_core x min p over the training points (>= alpha; = alpha:
  /// everywhere in D). The rim alpha <= p / min p < b_core lies beyond every training point.
  /// Default: 1 in d <= 2 (the mesh), alpha in d > 2 (docs/interpretation.md says why).
  std::optional<double> b_core;
  double converge_radius = 0.01;  ///< x L: the ball trajectories must reach
  /// x the longest demo's duration: the time they have to reach it. Longer, a start that crawls
  /// past a near-equilibrium counts as converging (the verifier, 60 s, finds an attractor there).
  double convergence_time = 10.0;
  int convergence_grid = 16;     ///< per side, over the demo box x 1.5 (2-D)
  int convergence_random = 200;  ///< random starts in the enlarged box (d > 2)
  int d1_starts = 200;           ///< (d1): trajectories from sampled points of D
  // Repair of an initial model that fails a condition (EXTENSION, docs/interpretation.md).
  bool repair = true;          ///< off: such a model is refused, as in the paper
  int repair_rounds = 8;       ///< rounds of raising the regularization of the Gaussians involved
  double repair_factor = 1.5;  ///< per round, on their rho_x
  // The field. Default (EXTENSION, docs/interpretation.md): Eq. 10's pieces blended
  // continuously, a band instead of a wall at D's edge, the speed capped. false: the paper's
  // Eq. 10 (hard subregions, A^1 xi outside D), which Table I is reproduced with.
  bool smooth_field = true;
  double plane_softness = 1.0;  ///< plane blends rise over 2 x this many stds past Phi^k
  double speed_cap = 1.2;       ///< |f| <= this x the demos' peak speed; 0: no cap
  /// Smooth field: f is made to descend V = xi^T P xi everywhere, P learned from the demos
  /// (trainer/lyapunov.hpp): a Lyapunov function, so no trajectory can stop or cycle.
  /// Default: on in d > 2 with the smooth field, off in d <= 2 (docs/interpretation.md says why).
  std::optional<bool> lyapunov;
  double descent_rate = 0.05;    ///< the least descent speed, x the demos' peak speed
  double descent_radius = 0.02;  ///< within sqrt(V) < this x L, the least speed ramps to 0
  double band_width = 2.0;       ///< w while merging (in D the field does not depend on it)
  /// Candidates for the final w, chosen by LODO error subject to the certificate (empty: keep
  /// band_width).
  std::vector<double> band_widths = {2.0, 4.0, 8.0, 16.0, 32.0};
  // Merging (Algorithm 1).
  std::uint64_t seed = 1;
  int restarts = 3;
  /// A rejected pair becomes untried again when a neighbour changes. Default: on in d <= 2,
  /// off in d > 2 (docs/interpretation.md says why).
  std::optional<bool> context_keys;
};

}  // namespace bmds::trainer

namespace bmds::trainer {

/// Every parameter finite and in its range (docs/input-formats.md, "Limits"): throws
/// InputError("options", 0, "--option", ...) naming the command-line option and the value.
/// train() calls it first; `bmds train` before it reads any input.
void check_parameters(const TrainParameters& params);

}  // namespace bmds::trainer
