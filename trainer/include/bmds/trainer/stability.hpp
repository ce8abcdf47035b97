// Sampled checks of Theorem 1's conditions on a candidate model (docs/interpretation.md).
// Everything is evaluated through the runtime's own functions over the packed view, so the
// checks certify the code that ships.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "bmds/trainer/check_set.hpp"
#include "bmds/trainer/density_table.hpp"
#include "bmds/trainer/mixture.hpp"
#include "bmds/trainer/parameters.hpp"

namespace bmds::trainer {

struct ConditionCount {
  long checked = 0;   ///< points where the condition applies
  long failed = 0;    ///< points where it is violated beyond the tolerance
  long boundary = 0;  ///< points within the tolerance band (|value| <= 1e-9 x scale): not failures
};

struct StabilityResult {
  bool a_holds = false;         ///< (a) f(0) = 0: Omega^1 at the target, in D, blend ~ 0
  double a_residual = 0.0;      ///< |pair blend at 0| before the runtime's exact-zero rule
  ConditionCount b;             ///< (b) in every subregion, inside D
  double b_worst = 0.0;         ///< most negative value / scale among the (b) failures
  ConditionCount c;             ///< (c) v^k . f > 0 on the active part of Phi^k, Omega^k side
  ConditionCount c_other_side;  ///< the same with Omega^(k-1)'s dynamics (reported only)
  ConditionCount d2;            ///< (d2) sliding on the edge of D runs along the motion
  long edge_points = 0;         ///< edge points that the Newton projection reached
  bool e_holds = false;         ///< (e) sym(A^1) negative definite
  double a1_max_sym_eig = 0.0;  ///< largest eigenvalue of sym(A^1)
  std::string first_failure;    ///< the first violation found, for messages

  /// Everything but (d) holds, allowing `b_budget` (b) failures (those of the initial model).
  bool core_passed(long b_budget = 0) const {
    return a_holds && e_holds && b.failed <= b_budget && c.failed == 0;
  }
};

class StabilityChecker {
 public:
  StabilityChecker(CheckSet set, const TrainParameters& params, double diag, double v_max);

  const CheckSet& check_set() const { return set_; }

  /// (a), (e), (b) on every check point and (c) on the hyperplanes of the Gaussians listed in
  /// `planes` (0-based; every plane when empty). With `stop_at_failure`, stops at the first
  /// failure of (a), (c), (e) or once (b) fails at more than `b_budget` points.
  StabilityResult check_core(const Mixture& model, const std::vector<int>& planes,
                             bool stop_at_failure, long b_budget = 0);

  /// (d2) on the edge of D: Newton-projects `edge` (d x E, updated in place, warm start) onto
  /// p = delta of `model` and checks the Filippov sliding velocity where f points out of D and
  /// A^1 xi points in.
  void check_edge(const Mixture& model, Eigen::MatrixXd& edge, int newton_iterations,
                  StabilityResult& result) const;

  /// Starting points for the edge: the check points nearest to p = delta of `model`.
  Eigen::MatrixXd edge_seeds(const Mixture& model, int count);

 private:
  CheckSet set_;
  DensityTable table_;
  const TrainParameters& params_;
  double diag_;
  double v_max_;
};

/// The direction "along the motion" in subregion `region` (0-based) at x: towards the target
/// in Omega^1, v^K in Omega^K, from mu_x^(k+1) to mu_x^k in between.
TrainerVector motion_direction(const Mixture& model, int region, const TrainerVector& x);

}  // namespace bmds::trainer
